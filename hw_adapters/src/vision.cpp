#include "seekd/hw/vision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "seekd/maps/polygon.hpp"
#include "seekd/vision/categories.hpp"
#include "seekd/vision/codec.hpp"

namespace seekd::hw {

vision::CameraPose PoseOf(const CameraFrame& f) {
  vision::CameraPose pose;
  pose.rotation = Eigen::Quaterniond(f.qw, f.qx, f.qy, f.qz).normalized().toRotationMatrix();
  pose.position = {f.x, f.y, f.z};
  return pose;
}

vision::Pinhole PinholeOf(const CameraFrame& f) {
  return {f.width, f.height, f.fx, f.fy, f.cx, f.cy};
}

std::optional<Eigen::Vector3d> PlaceOnFurniture(const vision::Pinhole& k,
                                                const vision::CameraPose& pose, cv::Point2f pixel,
                                                const std::vector<vision::Surface>& furniture) {
  const Eigen::Vector3d ray = vision::Ray(k, pose, pixel);
  std::optional<Eigen::Vector3d> on_top, nearest;
  double on_top_range = std::numeric_limits<double>::infinity();
  double nearest_gap = std::numeric_limits<double>::infinity();
  for (const auto& s : furniture) {
    if (s.polygon.size() < 3) continue;
    const auto hit = vision::HitPlane(pose, ray, s.height_m);
    if (!hit) continue;
    const Eigen::Vector2d xy = hit->head<2>();
    const double range = (*hit - pose.position).norm();
    if (maps::ContainsEvenOdd(s.polygon, xy)) {
      if (range < on_top_range) on_top_range = range, on_top = *hit;
      continue;
    }
    const double gap = maps::PointPolygonDistance(s.polygon, xy);
    if (gap >= nearest_gap) continue;
    nearest_gap = gap;
    const Eigen::Vector2d edge = maps::NearestOnBoundary(s.polygon, xy);
    nearest = Eigen::Vector3d(edge.x(), edge.y(), s.height_m);
  }
  return on_top ? on_top : nearest;
}

struct VisionDetector::Wanted {
  std::vector<std::shared_ptr<const vision::ObjectModel>> models;
  std::map<std::string, std::vector<std::string>> categories;  // per target that has some
  bool Empty() const { return models.empty() && categories.empty(); }
  bool HasModel(const std::string& object) const {
    return std::any_of(models.begin(), models.end(),
                       [&](const auto& m) { return m->object == object; });
  }
};

struct VisionDetector::Seen {
  cv::Mat image;  // BGR when boxes were looked for, grey otherwise
  std::vector<vision::Recognition> recognitions;
  std::vector<vision::CategoryBox> boxes;
};

namespace {

std::array<cv::Point2f, 4> Corners(const cv::Rect2d& r) {
  const auto x0 = static_cast<float>(r.x), y0 = static_cast<float>(r.y);
  const auto x1 = static_cast<float>(r.x + r.width), y1 = static_cast<float>(r.y + r.height);
  return {cv::Point2f(x0, y0), {x1, y0}, {x1, y1}, {x0, y1}};
}

PixelBox BoxOf(const std::array<cv::Point2f, 4>& outline) {
  const cv::Rect2f r = cv::boundingRect(std::vector<cv::Point2f>(outline.begin(), outline.end()));
  return {r.x, r.y, r.width, r.height};
}

// The middle of a box's lowest edge: where an upright object stands.
cv::Point2f FootOf(const cv::Rect2d& r) {
  return {static_cast<float>(r.x + r.width / 2), static_cast<float>(r.y + r.height)};
}

}  // namespace

VisionDetector::VisionDetector(Camera::Ptr camera, ModelSource models,
                               std::vector<vision::Surface> furniture,
                               VisionDetectorOptions options, CategorySource categories)
    : camera_(std::move(camera)),
      models_(std::move(models)),
      furniture_(std::move(furniture)),
      options_(options),
      categories_(std::move(categories)),
      recogniser_(options.recogniser) {}

Eigen::Vector3d VisionDetector::Locate(const CameraFrame& frame, cv::Point2f pixel) const {
  const vision::CameraPose pose = PoseOf(frame);
  if (auto p = PlaceOnFurniture(PinholeOf(frame), pose, pixel, furniture_)) return *p;
  // No furniture to put it on: a metre ahead of the camera, on the floor.
  const Eigen::Vector3d ahead = pose.rotation.col(2);
  const Eigen::Vector2d xy = pose.position.head<2>() + ahead.head<2>().normalized();
  return {xy.x(), xy.y(), 0.0};
}

Result<VisionDetector::Wanted> VisionDetector::Ask(const std::vector<std::string>& targets) const {
  Wanted wanted;
  if (models_) {
    SEEKD_ASSIGN_OR_RETURN(auto models, models_(targets));
    wanted.models = std::move(models);
  }
  if (categories_.detector && categories_.of) {
    SEEKD_ASSIGN_OR_RETURN(auto categories, categories_.of(targets));
    wanted.categories = std::move(categories);
  }
  return wanted;
}

Result<VisionDetector::Seen> VisionDetector::Look(const CameraFrame& frame,
                                                  const Wanted& wanted) const {
  const bool boxes = !wanted.categories.empty();
  auto image = boxes ? vision::DecodeBgr(frame.data, options_.max_frame_pixels)
                     : vision::DecodeGrey(frame.data, options_.max_frame_pixels);
  if (!image.ok()) return Status::Internal("the camera's frame: " + image.status().message());
  Seen seen{*image, {}, {}};
  if (boxes) {
    SEEKD_ASSIGN_OR_RETURN(auto found, categories_.detector->Detect(seen.image));
    seen.boxes = std::move(found);
  }
  if (!wanted.models.empty()) {
    cv::Mat grey = seen.image;
    if (grey.channels() == 3) cv::cvtColor(seen.image, grey, cv::COLOR_BGR2GRAY);
    std::vector<const vision::ObjectModel*> looked_for;
    for (const auto& m : wanted.models) looked_for.push_back(m.get());
    seen.recognitions = recogniser_.Find(grey, looked_for);
  }
  return seen;
}

Detection VisionDetector::Report(const CameraFrame& frame, const cv::Mat& image,
                                 const std::string& object, double confidence,
                                 const std::array<cv::Point2f, 4>& outline, cv::Point2f foot,
                                 std::string category) const {
  const Eigen::Vector3d at = Locate(frame, foot);
  Detection d{object,
              confidence,
              at.head<2>(),
              "",
              std::move(category),
              BoxOf(outline),
              furniture_.empty() ? std::nullopt : std::optional<double>(at.z())};
  const std::string label = (d.category.empty() ? object : object + " (" + d.category + ")") +
                            " " + std::to_string(confidence).substr(0, 4);
  if (auto jpeg = vision::Snapshot(image, outline, label, options_.snapshot); jpeg.ok()) {
    d.snapshot_jpeg = std::move(jpeg).value();
  }
  return d;
}

std::vector<Detection> VisionDetector::Match(const CameraFrame& frame, const Wanted& wanted,
                                             const Seen& seen) const {
  static const std::vector<std::string> kNoLabels;
  const auto& labels = categories_.detector ? categories_.detector->labels() : kNoLabels;
  auto category_of = [&](const vision::CategoryBox& b) {
    return std::string(vision::CategoryOfLabel(labels.at(static_cast<size_t>(b.label))));
  };
  std::vector<Detection> out;
  for (const auto& r : seen.recognitions) {
    const auto own = wanted.categories.find(r.object);
    if (own == wanted.categories.end()) {  // known by its images alone
      out.push_back(Report(frame, seen.image, r.object, r.confidence, r.corners, r.foot, ""));
      continue;
    }
    for (const auto& b : seen.boxes) {  // confirmed by a box of its categories
      if (vision::LabelIn(labels.at(static_cast<size_t>(b.label)), own->second) &&
          b.box.contains(cv::Point2d(r.centre))) {
        out.push_back(Report(frame, seen.image, r.object, r.confidence, Corners(b.box),
                             FootOf(b.box), category_of(b)));
        break;
      }
    }
  }
  for (const auto& [object, categories] : wanted.categories) {
    if (wanted.HasModel(object)) continue;  // found by its images above, or not at all
    for (const auto& b : seen.boxes) {
      if (!vision::LabelIn(labels.at(static_cast<size_t>(b.label)), categories)) continue;
      out.push_back(Report(frame, seen.image, object, b.score, Corners(b.box), FootOf(b.box),
                           category_of(b)));
    }
  }
  return out;
}

Result<std::vector<Detection>> VisionDetector::Detect(const std::vector<std::string>& targets,
                                                      double, Deadline deadline) {
  SEEKD_ASSIGN_OR_RETURN(auto wanted, Ask(targets));
  if (wanted.Empty()) return std::vector<Detection>{};
  SEEKD_ASSIGN_OR_RETURN(auto frame, camera_->Capture(deadline));
  if (Status s = CheckFrame(frame, options_.max_frame_pixels); !s.ok()) {
    return Status::Internal("the camera sent " + s.message());
  }
  SEEKD_ASSIGN_OR_RETURN(auto seen, Look(frame, wanted));
  return Match(frame, wanted, seen);
}

}  // namespace seekd::hw
