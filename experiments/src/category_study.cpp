#include "seekd/experiments/category_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "seekd/vision/categories.hpp"

namespace seekd::experiments {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

Result<TruthBox> ParseBox(const json& b, const cv::Size& size, const std::string& where) {
  if (!b.is_object() || !b.contains("category") || !b.contains("box") || !b["box"].is_array() ||
      b["box"].size() != 4) {
    return Status::InvalidArgument(where + ": a box needs a category and [x, y, width, height]");
  }
  TruthBox t;
  t.category = b["category"].get<std::string>();
  SEEKD_RETURN_IF_ERROR(vision::ValidateCategories({t.category}).WithPrefix(where));
  const auto& v = b["box"];
  t.box = {v[0].get<double>(), v[1].get<double>(), v[2].get<double>(), v[3].get<double>()};
  t.ignore = b.value("ignore", false);
  const cv::Rect2d frame(0, 0, size.width, size.height);
  if (t.box.width <= 0 || t.box.height <= 0 || (t.box & frame) != t.box) {
    return Status::InvalidArgument(fmt::format("{}: the {} box [{}, {}, {}, {}] is empty or "
                                               "outside the {} x {} photo", where, t.category,
                                               t.box.x, t.box.y, t.box.width, t.box.height,
                                               size.width, size.height));
  }
  return t;
}

Result<StudyImage> ParseImage(const json& entry, const fs::path& dir) {
  StudyImage image;
  image.file = entry.value("file", "");
  image.source = entry.value("source", "");
  const std::string where = (dir / "study.json").string() + ": " + image.file;
  const std::string split = entry.value("split", "");
  if (split != "tuning" && split != "reported") {
    return Status::InvalidArgument(where + ": the split must be \"tuning\" or \"reported\"");
  }
  image.reported = split == "reported";
  const cv::Mat photo = cv::imread((dir / image.file).string());
  if (photo.empty() || image.source.empty()) {
    return Status::InvalidArgument(where + ": the photo cannot be read or has no source");
  }
  for (const auto& b : entry.value("boxes", json::array())) {
    SEEKD_ASSIGN_OR_RETURN(auto box, ParseBox(b, photo.size(), where));
    image.boxes.push_back(std::move(box));
  }
  return image;
}

double Iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  return inter > 0 ? inter / (a.area() + b.area() - inter) : 0;
}

// Counts one photo's detections of `category` into `c`.
void CountImage(const ImageOutcome& o, const std::string& category, double threshold, Counts& c) {
  std::vector<const Scored*> kept;
  for (const auto& d : o.detections) {
    if (d.category == category && d.score >= threshold) kept.push_back(&d);
  }
  std::sort(kept.begin(), kept.end(), [](auto* a, auto* b) { return a->score > b->score; });
  std::vector<bool> matched(o.image.boxes.size(), false);
  for (const Scored* d : kept) {
    int best = -1;
    double best_iou = 0.5;
    bool ignored = false;
    for (size_t i = 0; i < o.image.boxes.size(); ++i) {
      const TruthBox& t = o.image.boxes[i];
      if (t.category != category) continue;
      if (t.ignore) {
        ignored = ignored || (d->box & t.box).area() >= 0.5 * d->box.area();
        continue;
      }
      if (const double iou = Iou(d->box, t.box); !matched[i] && iou >= best_iou) {
        best = static_cast<int>(i), best_iou = iou;
      }
    }
    if (best >= 0) {
      matched[static_cast<size_t>(best)] = true, ++c.tp;
    } else if (!ignored) {
      ++c.fp;
    }
  }
  for (size_t i = 0; i < o.image.boxes.size(); ++i) {
    const TruthBox& t = o.image.boxes[i];
    if (t.category == category && !t.ignore && !matched[i]) ++c.fn;
  }
}

}  // namespace

Result<std::vector<StudyImage>> LoadCategoryStudy(const std::string& categories_dir) {
  const fs::path dir(categories_dir);
  std::ifstream in(dir / "study.json");
  const json root = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded() || !root.contains("images")) {
    return Status::InvalidArgument((dir / "study.json").string() +
                                   " is missing or not JSON with an images list");
  }
  std::vector<StudyImage> out;
  for (const auto& entry : root["images"]) {
    SEEKD_ASSIGN_OR_RETURN(auto image, ParseImage(entry, dir));
    out.push_back(std::move(image));
  }
  for (const std::string split : {"tuning", "reported"}) {
    std::vector<fs::path> negatives;
    std::error_code error;
    for (const auto& e : fs::directory_iterator(dir / "negatives" / split, error)) {
      if (e.path().extension() == ".jpg") negatives.push_back(e.path());
    }
    if (error) return Status::InvalidArgument((dir / "negatives" / split).string() + ": " +
                                              error.message());
    std::sort(negatives.begin(), negatives.end());
    for (const auto& p : negatives) {
      out.push_back({"negatives/" + split + "/" + p.filename().string(),
                     "negatives (data/images/README.md)", {}, true, split == "reported"});
    }
  }
  return out;
}

Result<std::vector<ImageOutcome>> RunCategoryStudy(const std::vector<StudyImage>& images,
                                                   const std::string& categories_dir,
                                                   vision::CategoryDetector& detector,
                                                   int tiles) {
  std::vector<ImageOutcome> out;
  for (const auto& image : images) {
    const cv::Mat photo = cv::imread((fs::path(categories_dir) / image.file).string());
    const auto start = std::chrono::steady_clock::now();
    auto boxes = detector.Detect(photo, tiles);
    const auto end = std::chrono::steady_clock::now();
    if (!boxes.ok()) return boxes.status().WithPrefix(image.file);
    ImageOutcome o{image, {}, std::chrono::duration<double, std::milli>(end - start).count()};
    for (const auto& b : *boxes) {
      const std::string_view category =
          vision::CategoryOfLabel(detector.labels().at(static_cast<size_t>(b.label)));
      if (!category.empty()) o.detections.push_back({std::string(category), b.score, b.box});
    }
    out.push_back(std::move(o));
  }
  return out;
}

std::map<std::string, Counts> CountAt(const std::vector<ImageOutcome>& outcomes, double threshold) {
  std::map<std::string, Counts> out;
  for (const auto& c : vision::KnownCategories()) {
    Counts& counts = out[std::string(c.name)];
    for (const auto& o : outcomes) {
      if (!o.image.negative) CountImage(o, std::string(c.name), threshold, counts);
    }
    Counts& all = out["all"];
    all.tp += counts.tp, all.fp += counts.fp, all.fn += counts.fn;
  }
  return out;
}

std::vector<ImageOutcome> Split(const std::vector<ImageOutcome>& outcomes, bool reported) {
  std::vector<ImageOutcome> out;
  std::copy_if(outcomes.begin(), outcomes.end(), std::back_inserter(out),
               [reported](const ImageOutcome& o) { return o.image.reported == reported; });
  return out;
}

double ChooseThreshold(const std::vector<ImageOutcome>& tuning) {
  double chosen = 0.5, best_recall = -1;
  for (int i = 4; i <= 16; ++i) {
    const double t = i * 0.05;
    const Counts all = CountAt(tuning, t).at("all");
    if (all.Precision() < 0.8 || FalsePositivesPerNegative(tuning, t) > 0.05) continue;
    if (all.Recall() >= best_recall) best_recall = all.Recall(), chosen = t;
  }
  return chosen;
}

double FalsePositivesPerNegative(const std::vector<ImageOutcome>& outcomes, double threshold) {
  int negatives = 0, fp = 0;
  for (const auto& o : outcomes) {
    if (!o.image.negative) continue;
    ++negatives;
    for (const auto& d : o.detections) fp += d.score >= threshold ? 1 : 0;
  }
  return negatives > 0 ? static_cast<double>(fp) / negatives : 0;
}

Result<std::vector<SizeSample>> RunSizeStudy(const std::vector<StudyImage>& images,
                                             const std::string& categories_dir,
                                             vision::CategoryDetector& detector,
                                             double threshold) {
  static constexpr double kScales[] = {1.0, 0.7, 0.5, 0.35, 0.25, 0.18, 0.125, 0.09};
  std::vector<SizeSample> out;
  for (const auto& image : images) {
    if (image.negative) continue;
    const cv::Mat photo = cv::imread((fs::path(categories_dir) / image.file).string());
    for (double s : kScales) {
      cv::Mat frame(photo.size(), photo.type(), cv::Scalar::all(128)), small;
      cv::resize(photo, small, cv::Size(), s, s, cv::INTER_AREA);
      const cv::Point2d at((photo.cols - small.cols) / 2, (photo.rows - small.rows) / 2);
      small.copyTo(frame(cv::Rect(cv::Point(at), small.size())));
      auto boxes = detector.Detect(frame);
      if (!boxes.ok()) return boxes.status().WithPrefix(image.file);
      for (const auto& t : image.boxes) {
        if (t.ignore) continue;
        const cv::Rect2d shrunk(at.x + t.box.x * s, at.y + t.box.y * s, t.box.width * s,
                                t.box.height * s);
        const bool seen = std::any_of(boxes->begin(), boxes->end(), [&](const auto& b) {
          return b.score >= threshold && Iou(b.box, shrunk) >= 0.5 &&
                 vision::CategoryOfLabel(detector.labels().at(static_cast<size_t>(b.label))) ==
                     t.category;
        });
        out.push_back({t.category, shrunk.width / photo.cols, seen});
      }
    }
  }
  return out;
}

std::vector<CurvePoint> SizeCurve(const std::vector<SizeSample>& samples) {
  std::vector<CurvePoint> out;
  for (double lo = 0.02; lo < 1.0; lo *= 2) {
    const double hi = lo * 2 >= 1.0 ? 1.0001 : lo * 2;
    CurvePoint p{std::sqrt(lo * std::min(hi, 1.0)), 0, 0};
    int hits = 0;
    for (const auto& s : samples) {
      if (s.width_share < lo || s.width_share >= hi) continue;
      ++p.samples, hits += s.detected ? 1 : 0;
    }
    p.probability = p.samples > 0 ? static_cast<double>(hits) / p.samples : 0;
    if (p.samples > 0) out.push_back(p);
  }
  return out;
}

std::string DetectorCurveJson(const std::vector<CurvePoint>& curve,
                              const std::vector<ImageOutcome>& outcomes, double threshold) {
  const int fp = CountAt(outcomes, threshold).at("all").fp;
  const double negatives_fp = FalsePositivesPerNegative(outcomes, threshold);
  int negatives = 0;
  for (const auto& o : outcomes) negatives += o.image.negative ? 1 : 0;
  const double per_photo =
      (fp + negatives_fp * negatives) / std::max<double>(1, static_cast<double>(outcomes.size()));
  json points = json::array();
  for (const auto& p : curve) {
    points.push_back({{"width_share", std::round(p.width_share * 1e4) / 1e4},
                      {"probability", std::round(p.probability * 1e4) / 1e4},
                      {"samples", p.samples}});
  }
  json root = {{"about", "The category detector's measured detection probability against the "
                         "object's width as a share of the frame's, and its false positives per "
                         "photo, at its threshold: written by seekd-lab --category-study "
                         "(docs/detection.md). The simulator's coin toss reads it "
                         "(detection_curve)."},
               {"threshold", threshold},
               {"false_alarm_rate", std::round(per_photo * 1e4) / 1e4},
               {"curve", points}};
  return root.dump(2) + "\n";
}

}  // namespace seekd::experiments
