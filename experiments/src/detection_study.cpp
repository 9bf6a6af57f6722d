#include "seekd/experiments/detection_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <random>
#include <sstream>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "seekd/experiments/format.hpp"
#include "seekd/experiments/statistics.hpp"
#include "seekd/vision/scene.hpp"

namespace seekd::experiments {

namespace {

namespace fs = std::filesystem;
using vision::Card;

struct Picture {
  std::string name;
  cv::Mat grey;
};

Result<std::vector<Picture>> LoadPictures(const fs::path& dir) {
  std::vector<Picture> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".jpg") continue;
    cv::Mat grey = cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE);
    if (grey.empty()) return Status::InvalidArgument("cannot read " + e.path().string());
    out.push_back({e.path().stem().string(), grey});
  }
  if (ec || out.empty()) return Status::NotFound("no pictures in " + dir.string());
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// One generated frame: what is in it and where each picture's outline lands.
struct Frame {
  cv::Mat image;
  double distance_m = 0;
  std::string present;  // the target in view, or ""
  cv::Rect present_box;
};

// Lateral positions (m) for n pictures at depth d, apart by at least `gap`, inside the view.
std::vector<double> Slots(int n, double d, double gap, std::mt19937_64& rng) {
  for (int attempt = 0; attempt < 50; ++attempt) {
    std::vector<double> ys;
    for (int i = 0; i < n; ++i) ys.push_back(Uniform(rng, -0.4 * d, 0.4 * d));
    std::sort(ys.begin(), ys.end());
    bool ok = true;
    for (int i = 1; i < n; ++i) ok = ok && ys[i] - ys[i - 1] >= gap;
    if (ok) return ys;
  }
  return {0.0};
}

Frame MakeFrame(const std::vector<Picture>& objects, const std::vector<Picture>& distractors,
                const std::vector<size_t>& targets, const std::string& condition,
                const DetectionStudyOptions& options, std::mt19937_64& rng) {
  const vision::Pinhole k;
  const vision::CameraPose pose = vision::MountedCamera(0, 0, 0, 1.0, 0.35);
  Frame f;
  // Where the picture in view is wholly in the frame (a near, low table can hide below it).
  double d = 0, h = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    d = Uniform(rng, 0.5, 2.5);
    h = Uniform(rng, 0.45, 0.8);
    const auto low = vision::Project(k, pose, {d, 0, h});
    const auto high = vision::Project(k, pose, {d, 0, h + 0.8 * options.object_width_m});
    if (low && high && low->y < k.height - 4 && high->y > 4) break;
  }
  f.distance_m = d;
  const vision::Surface table{{{d - 0.3, -1.5}, {d + 0.6, -1.5}, {d + 0.6, 1.5}, {d - 0.3, 1.5}},
                              h};
  // The scene: maybe one target, one or two distractors, maybe an object that is no target.
  std::vector<const Picture*> shown;
  if (Uniform(rng, 0, 1) < 0.7) {
    shown.push_back(&objects[targets[std::uniform_int_distribution<size_t>(0, 2)(rng)]]);
    f.present = shown.back()->name;
  }
  const int n_distractors = std::uniform_int_distribution<int>(1, 2)(rng);
  for (int i = 0; i < n_distractors; ++i) {
    shown.push_back(&distractors[std::uniform_int_distribution<size_t>(0, distractors.size() - 1)(rng)]);
  }
  if (Uniform(rng, 0, 1) < 0.5) {
    for (size_t o = 0; o < objects.size(); ++o) {
      if (std::find(targets.begin(), targets.end(), o) == targets.end()) {
        shown.push_back(&objects[o]);
        break;
      }
    }
  }
  const std::vector<double> ys =
      Slots(static_cast<int>(shown.size()), d, 1.15 * options.object_width_m, rng);
  std::vector<Card> cards;
  for (size_t i = 0; i < shown.size() && i < ys.size(); ++i) {
    const double x = i == 0 ? d : d + Uniform(rng, 0.0, 0.3);
    const double facing = std::atan2(-ys[i], -x) + Uniform(rng, -0.6, 0.6);
    cards.push_back(vision::UprightCard(shown[i]->grey, {x, ys[i], h}, facing,
                                        options.object_width_m));
    if (condition == "occluded" && shown[i]->name == f.present) cards.back().occluded = 0.3;
    if (shown[i]->name == f.present) {
      std::vector<cv::Point2f> px;
      for (const auto& c : cards.back().corners) px.push_back(*vision::Project(k, pose, c));
      f.present_box = cv::boundingRect(px);
    }
  }
  if (ys.size() < shown.size() && !f.present.empty() && cards.empty()) f.present.clear();
  f.image = vision::Render(k, pose, {table}, cards, ConditionsFor(condition, rng), rng);
  return f;
}

}  // namespace

vision::Conditions ConditionsFor(const std::string& name, std::mt19937_64& rng) {
  vision::Conditions c{.blur_sigma_px = 0.5, .noise_sd = 2};
  if (name == "blur") c.blur_sigma_px = Uniform(rng, 1.0, 2.0);
  if (name == "noise") c.noise_sd = 12;
  if (name == "lighting") {
    c.gain = Uniform(rng, 0, 1) < 0.5 ? Uniform(rng, 0.4, 0.6) : Uniform(rng, 1.4, 1.6);
    c.bias = Uniform(rng, -20, 20);
  }
  return c;
}

Result<DetectionStudy> RunDetectionStudy(const DetectionStudyOptions& options) {
  SEEKD_ASSIGN_OR_RETURN(auto objects, LoadPictures(fs::path(options.images_dir) / "objects"));
  SEEKD_ASSIGN_OR_RETURN(auto distractors,
                         LoadPictures(fs::path(options.images_dir) / "distractors"));
  if (objects.size() < 4) return Status::InvalidArgument("the study needs 4 or more objects");
  cv::setNumThreads(1);  // latency on one core
  const vision::Recogniser recogniser(options.recogniser);
  std::vector<vision::ObjectModel> models;
  for (const auto& p : objects) {
    auto m = recogniser.Model(p.name, p.name, p.grey);
    if (!m.ok()) return m.status().WithPrefix(p.name);
    models.push_back(std::move(m).value());
  }
  DetectionStudy study;
  std::mt19937_64 rng(options.seed);
  for (int i = 0; i < options.frames; ++i) {
    std::vector<size_t> order(objects.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    const std::vector<size_t> targets(order.begin(), order.begin() + 3);
    const std::string& condition = kDetectionConditions[static_cast<size_t>(i) % kDetectionConditions.size()];
    const Frame frame = MakeFrame(objects, distractors, targets, condition, options, rng);
    std::vector<const vision::ObjectModel*> looked_for;
    for (size_t t : targets) looked_for.push_back(&models[t]);
    const auto start = std::chrono::steady_clock::now();
    const auto found = recogniser.Find(frame.image, looked_for);
    study.latency_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    for (size_t t : targets) {
      DetectionCheck c{condition, frame.distance_m, (objects)[t].name, false, 0, false};
      c.present = c.target == frame.present;
      for (const auto& r : found) {
        if (r.object != c.target) continue;
        c.confidence = r.confidence;
        c.correct = c.present && frame.present_box.contains(cv::Point(r.centre));
      }
      study.checks.push_back(c);
    }
  }
  return study;
}

double ChooseThreshold(const std::vector<DetectionCheck>& checks, double max_fp) {
  // The highest threshold with the best recall among those with at most max_fp false
  // positives: as strict as possible without losing a detection.
  auto all = [](const DetectionCheck&) { return true; };
  double best_t = 1.0, best_recall = -1;
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0;
    const Rates r = RatesAt(checks, t, all);
    if (r.false_positive > max_fp) continue;
    if (r.recall >= best_recall) best_recall = r.recall, best_t = t;
  }
  return best_t;
}

std::string DetectionStudyCsv(const DetectionStudy& study) {
  std::ostringstream out;
  out << "condition,distance_m,target,present,confidence,correct\n";
  for (const auto& c : study.checks) {
    out << c.condition << "," << Fixed(c.distance_m, 3) << "," << c.target << ","
        << (c.present ? 1 : 0) << "," << Fixed(c.confidence, 4) << "," << (c.correct ? 1 : 0)
        << "\n";
  }
  return out.str();
}

}  // namespace seekd::experiments
