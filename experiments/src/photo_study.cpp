#include "seekd/experiments/photo_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "seekd/experiments/detection_study.hpp"
#include "seekd/vision/scene.hpp"

namespace seekd::experiments {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kFrameWidth = 640, kFrameHeight = 480;

Result<cv::Mat> ReadGrey(const fs::path& path) {
  cv::Mat grey = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (grey.empty()) return Status::InvalidArgument("cannot read the photo " + path.string());
  return grey;
}

Result<std::vector<cv::Point2f>> ReadOutline(const json& j, const std::string& what) {
  std::vector<cv::Point2f> out;
  if (!j.is_array() || j.size() != 4) {
    return Status::InvalidArgument(what + ": an outline is four [x, y] points");
  }
  for (const auto& p : j) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      return Status::InvalidArgument(what + ": an outline point is [x, y]");
    }
    out.emplace_back(p[0].get<float>(), p[1].get<float>());
  }
  return out;
}

std::vector<cv::Point2f> Corners(const cv::Mat& image) {
  const auto w = static_cast<float>(image.cols), h = static_cast<float>(image.rows);
  return {{0, 0}, {w, 0}, {w, h}, {0, h}};
}

// The outlined part of a photo, warped to a rectangle of its own size: what a user's photo of
// the object, taken square on, would be.
cv::Mat Rectified(const cv::Mat& photo, const std::vector<cv::Point2f>& q) {
  const float w = static_cast<float>(std::max(cv::norm(q[1] - q[0]), cv::norm(q[2] - q[3])));
  const float h = static_cast<float>(std::max(cv::norm(q[3] - q[0]), cv::norm(q[2] - q[1])));
  cv::Mat out;
  const cv::Mat to = cv::Mat(cv::Size(std::lround(w), std::lround(h)), CV_8U);
  cv::warpPerspective(photo, out, cv::getPerspectiveTransform(q, Corners(to)), to.size());
  return out;
}

Result<PhotoObject> LoadObject(const json& j, const fs::path& dir) {
  PhotoObject o;
  o.name = j.value("name", "");
  const std::string what = "views.json object '" + o.name + "'";
  if (o.name.empty() || !j.contains("reference") || !j.contains("view")) {
    return Status::InvalidArgument(what + ": needs a name, a reference and a view");
  }
  const json& ref = j["reference"];
  const json& view = j["view"];
  auto reference = ReadGrey(dir / ref.value("image", ""));
  if (!reference.ok()) return reference.status().WithPrefix(what);
  o.reference = *reference;
  if (ref.contains("outline")) {
    auto q = ReadOutline(ref["outline"], what + " reference");
    if (!q.ok()) return q.status();
    o.reference = Rectified(o.reference, *q);
  }
  auto photo = ReadGrey(dir / view.value("image", ""));
  if (!photo.ok()) return photo.status().WithPrefix(what);
  o.view = *photo;
  if (view.contains("homography")) {
    cv::FileStorage file((dir / view["homography"].get<std::string>()).string(),
                         cv::FileStorage::READ);
    cv::Mat h;
    if (file.isOpened()) file.root()[file.root().keys().front()] >> h;
    if (h.size() != cv::Size(3, 3)) return Status::InvalidArgument(what + ": no 3x3 homography");
    cv::perspectiveTransform(Corners(o.reference), o.outline, h);
    return o;
  }
  SEEKD_ASSIGN_OR_RETURN(auto q, ReadOutline(view.value("outline", json()), what + " view"));
  o.outline = q;
  return o;
}

Result<std::vector<std::pair<std::string, cv::Mat>>> LoadNegatives(const fs::path& dir) {
  std::vector<std::pair<std::string, cv::Mat>> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".jpg") continue;
    SEEKD_ASSIGN_OR_RETURN(auto grey, ReadGrey(e.path()));
    out.emplace_back(e.path().filename().string(), grey);
  }
  if (ec || out.size() < 2) return Status::NotFound("fewer than 2 photos in " + dir.string());
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// A negative photo scaled to cover the frame and cropped at a random place.
cv::Mat Background(const cv::Mat& photo, std::mt19937_64& rng) {
  const double s = std::max(static_cast<double>(kFrameWidth) / photo.cols,
                            static_cast<double>(kFrameHeight) / photo.rows);
  cv::Mat scaled;
  cv::resize(photo, scaled, {}, s * 1.0001, s * 1.0001, cv::INTER_AREA);
  const int x = static_cast<int>(Uniform(rng, 0, scaled.cols - kFrameWidth));
  const int y = static_cast<int>(Uniform(rng, 0, scaled.rows - kFrameHeight));
  return scaled(cv::Rect(x, y, kFrameWidth, kFrameHeight)).clone();
}

struct Pasted {
  std::vector<cv::Point2f> outline;  // in the frame
  double width_px = 0;               // the object's outline's width before turning
};

// Pastes the object's view (its outline's bounding box and a margin) into the frame, the object
// `width_px` wide (less when the photo would not fit) and turned by up to 15 degrees.
Pasted Paste(const PhotoObject& o, double width_px, std::mt19937_64& rng, cv::Mat& frame) {
  const cv::Rect box = cv::boundingRect(o.outline);
  const int margin = box.width / 6;
  const cv::Rect crop =
      cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
      cv::Rect(0, 0, o.view.cols, o.view.rows);
  const double s = std::min({width_px / box.width, 0.9 * kFrameWidth / crop.width,
                             0.9 * kFrameHeight / crop.height});
  const double turn = Uniform(rng, -15, 15);
  const double half = 0.5 * std::hypot(crop.width, crop.height) * s;
  const cv::Point2f at(static_cast<float>(Uniform(rng, std::min(half, kFrameWidth / 2.0),
                                                  std::max(kFrameWidth - half, kFrameWidth / 2.0))),
                       static_cast<float>(Uniform(rng, std::min(half, kFrameHeight / 2.0),
                                                  std::max(kFrameHeight - half, kFrameHeight / 2.0))));
  const cv::Point2f centre(static_cast<float>(crop.x + crop.width / 2.0),
                           static_cast<float>(crop.y + crop.height / 2.0));
  cv::Mat a = cv::getRotationMatrix2D(centre, turn, s);
  a.at<double>(0, 2) += at.x - centre.x;
  a.at<double>(1, 2) += at.y - centre.y;
  cv::Mat mask(o.view.size(), CV_8U, cv::Scalar(0)), warped, warped_mask;
  mask(crop).setTo(255);
  cv::warpAffine(o.view, warped, a, frame.size(), cv::INTER_AREA);
  cv::warpAffine(mask, warped_mask, a, frame.size(), cv::INTER_NEAREST);
  warped.copyTo(frame, warped_mask);
  Pasted out;
  cv::transform(o.outline, out.outline, a);
  out.width_px = s * box.width;
  return out;
}

// Hides 30 % of the object's width, on one side, under a patch of the background photo.
void Occlude(const std::vector<cv::Point2f>& outline, const cv::Mat& background,
             std::mt19937_64& rng, cv::Mat& frame) {
  const cv::Rect box = cv::boundingRect(outline) & cv::Rect(0, 0, frame.cols, frame.rows);
  const int w = std::max(1, static_cast<int>(0.3 * box.width));
  const int x = Uniform(rng, 0, 1) < 0.5 ? box.x : box.x + box.width - w;
  const cv::Rect hide(x, box.y, w, box.height);
  background(hide).copyTo(frame(hide));
}

struct Scene {
  cv::Mat image;
  std::string shown;
  std::vector<cv::Point2f> outline;
  double width_px = 0;
};

Scene MakeScene(const std::vector<PhotoObject>& objects, const cv::Mat& negative,
                const std::string& condition, const PhotoStudyOptions& options,
                std::mt19937_64& rng) {
  Scene scene;
  const cv::Mat background = Background(negative, rng);
  scene.image = background.clone();
  if (Uniform(rng, 0, 1) < options.object_share) {
    const auto& o = objects[std::uniform_int_distribution<size_t>(0, objects.size() - 1)(rng)];
    scene.shown = o.name;
    const Pasted pasted = Paste(o, Uniform(rng, 50, 220), rng, scene.image);
    scene.outline = pasted.outline;
    scene.width_px = pasted.width_px;
    if (condition == "occluded") Occlude(scene.outline, Background(negative, rng), rng, scene.image);
  }
  vision::Degrade(ConditionsFor(condition, rng), rng, scene.image);
  return scene;
}

cv::Mat Sample(const Scene& scene, const std::vector<vision::Recognition>& found) {
  cv::Mat out;
  cv::cvtColor(scene.image, out, cv::COLOR_GRAY2BGR);
  auto draw = [&](const std::vector<cv::Point2f>& q, const cv::Scalar& colour) {
    std::vector<cv::Point> p(q.begin(), q.end());
    cv::polylines(out, p, true, colour, 2);
  };
  if (!scene.outline.empty()) draw(scene.outline, {0, 200, 0});
  for (const auto& r : found) {
    draw({r.corners.begin(), r.corners.end()}, {0, 0, 255});
    cv::putText(out, r.object, r.centre, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 255}, 1);
  }
  return out;
}

PhotoFrame Judge(const Scene& scene, const std::vector<vision::Recognition>& found) {
  PhotoFrame f;
  f.shown = scene.shown;
  f.width_px = scene.width_px;
  for (const auto& r : found) {
    const bool inside = !scene.outline.empty() &&
                        cv::pointPolygonTest(scene.outline, r.centre, false) >= 0;
    f.reports.push_back({r.object, r.confidence, r.object == scene.shown && inside});
  }
  return f;
}

}  // namespace

Result<std::vector<PhotoObject>> LoadPhotoObjects(const std::string& images_dir) {
  const fs::path dir(images_dir);
  std::ifstream in(dir / "study" / "views.json");
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("objects") || !j["objects"].is_array()) {
    return Status::InvalidArgument((dir / "study" / "views.json").string() +
                                   " is not a JSON object with an 'objects' array");
  }
  std::vector<PhotoObject> out;
  for (const auto& o : j["objects"]) {
    SEEKD_ASSIGN_OR_RETURN(auto object, LoadObject(o, dir));
    out.push_back(std::move(object));
  }
  return out;
}

Result<PhotoStudy> RunPhotoStudy(const PhotoStudyOptions& options) {
  SEEKD_ASSIGN_OR_RETURN(auto objects, LoadPhotoObjects(options.images_dir));
  SEEKD_ASSIGN_OR_RETURN(auto negatives,
                         LoadNegatives(fs::path(options.images_dir) / "study" / "negatives"));
  cv::setNumThreads(1);  // latency on one core
  const vision::Recogniser recogniser(options.recogniser);
  std::vector<vision::ObjectModel> models;
  for (const auto& o : objects) {
    auto m = recogniser.Model(o.name, o.name, o.reference);
    if (!m.ok()) return m.status().WithPrefix(o.name);
    models.push_back(std::move(m).value());
  }
  std::vector<const vision::ObjectModel*> all;
  for (const auto& m : models) all.push_back(&m);
  PhotoStudy study;
  study.objects = static_cast<int>(all.size());
  std::mt19937_64 rng(options.seed);
  for (int i = 0; i < options.frames; ++i) {
    const bool tuning = i % 2 == 0;  // even photos tune, odd ones report
    const size_t half = (negatives.size() + (tuning ? 1 : 0)) / 2;
    const size_t pick = 2 * std::uniform_int_distribution<size_t>(0, half - 1)(rng) + (tuning ? 0 : 1);
    const auto& [name, photo] = (negatives)[pick];
    const std::string& condition =
        kDetectionConditions[static_cast<size_t>(i / 2) % kDetectionConditions.size()];
    const Scene scene = MakeScene(objects, photo, condition, options, rng);
    const auto start = std::chrono::steady_clock::now();
    const auto found = recogniser.Find(scene.image, all);
    if (i < options.samples) study.samples.push_back(Sample(scene, found));
    PhotoFrame f = Judge(scene, found);
    f.latency_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                             start).count();
    f.tuning = tuning;
    f.condition = condition;
    f.background = name;
    study.frames.push_back(std::move(f));
  }
  std::vector<PhotoFrame> tuning;
  for (const auto& f : study.frames)
    if (f.tuning) tuning.push_back(f);
  study.threshold = ChoosePhotoThreshold(tuning, options.max_fp_per_frame);
  return study;
}

double ChoosePhotoThreshold(const std::vector<PhotoFrame>& frames, double max_fp_per_frame) {
  auto all = [](const PhotoFrame&) { return true; };
  double best_t = 1.0, best_recall = -1;
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0;
    const PhotoRates r = PhotoRatesAt(frames, t, all);
    if (r.fp_per_frame > max_fp_per_frame) continue;
    if (r.recall >= best_recall) best_recall = r.recall, best_t = t;
  }
  return best_t;
}

}  // namespace seekd::experiments
