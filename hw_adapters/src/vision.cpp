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

namespace {

Eigen::Vector2d NearestOnBoundary(const maps::Polygon& polygon, const Eigen::Vector2d& p) {
  Eigen::Vector2d best = polygon.front();
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    const double len2 = (b - a).squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + t * (b - a);
    if ((q - p).norm() < best_d) best_d = (q - p).norm(), best = q;
  }
  return best;
}

// The height of the furniture under `xy` (the floor's, 0, when there is none).
double HeightAt(const std::vector<vision::Surface>& furniture, const Eigen::Vector2d& xy) {
  for (const auto& s : furniture) {
    if (s.polygon.size() >= 3 && maps::ContainsEvenOdd(s.polygon, xy)) return s.height_m;
  }
  return 0.0;
}

// A fixed turn per object (+-0.4 rad), so that each stands its own way.
double TurnOf(const std::string& name) {
  const auto h = std::hash<std::string>{}(name);
  return (static_cast<double>(h % 1000) / 1000.0 - 0.5) * 0.8;
}

}  // namespace

vision::CameraPose PoseOf(const CameraFrame& f) {
  vision::CameraPose pose;
  pose.rotation = Eigen::Quaterniond(f.qw, f.qx, f.qy, f.qz).normalized().toRotationMatrix();
  pose.position = {f.x, f.y, f.z};
  return pose;
}

vision::Pinhole PinholeOf(const CameraFrame& f) {
  return {f.width, f.height, f.fx, f.fy, f.cx, f.cy};
}

std::optional<Eigen::Vector2d> PlaceOnFurniture(const vision::Pinhole& k,
                                                const vision::CameraPose& pose, cv::Point2f pixel,
                                                const std::vector<vision::Surface>& furniture) {
  const Eigen::Vector3d ray = vision::Ray(k, pose, pixel);
  std::optional<Eigen::Vector2d> on_top, nearest;
  double on_top_range = std::numeric_limits<double>::infinity();
  double nearest_gap = std::numeric_limits<double>::infinity();
  for (const auto& s : furniture) {
    if (s.polygon.size() < 3) continue;
    const auto hit = vision::HitPlane(pose, ray, s.height_m);
    if (!hit) continue;
    const Eigen::Vector2d xy = hit->head<2>();
    const double range = (*hit - pose.position).norm();
    if (maps::ContainsEvenOdd(s.polygon, xy)) {
      if (range < on_top_range) on_top_range = range, on_top = xy;
      continue;
    }
    const double gap = maps::PointPolygonDistance(s.polygon, xy);
    if (gap < nearest_gap) nearest_gap = gap, nearest = NearestOnBoundary(s.polygon, xy);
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

Eigen::Vector2d VisionDetector::Locate(const CameraFrame& frame, cv::Point2f pixel) const {
  const vision::CameraPose pose = PoseOf(frame);
  if (auto xy = PlaceOnFurniture(PinholeOf(frame), pose, pixel, furniture_)) return *xy;
  // No furniture to put it on: a metre ahead of the camera.
  const Eigen::Vector3d ahead = pose.rotation.col(2);
  return pose.position.head<2>() + ahead.head<2>().normalized();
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
  Detection d{object, confidence, Locate(frame, foot), "", std::move(category), BoxOf(outline)};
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

SimCamera::SimCamera(std::shared_ptr<SimRobot> robot, std::vector<vision::Surface> furniture,
                     PictureSource pictures, SimCameraOptions options)
    : robot_(std::move(robot)),
      furniture_(std::move(furniture)),
      pictures_(std::move(pictures)),
      options_(options),
      rng_(options.seed) {}

double SimCamera::Tilt(const Pose2D& robot) const {
  const double half_fov = std::atan2(options_.pinhole.cx, options_.pinhole.fx);
  double best = std::numeric_limits<double>::infinity(), pitch = options_.pitch_rad;
  for (const auto& s : furniture_) {
    if (s.polygon.size() < 3) continue;
    const Eigen::Vector2d q = NearestOnBoundary(s.polygon, robot.xy());
    const Eigen::Vector2d to = q - robot.xy();
    const double d = to.norm();
    if (d < 0.05 || d >= best) continue;
    const double bearing = std::remainder(std::atan2(to.y(), to.x()) - robot.yaw, 2 * M_PI);
    if (std::abs(bearing) > half_fov) continue;
    best = d;
    pitch = std::atan2(options_.height_m - (s.height_m + 0.1), d + 0.1);
  }
  return pitch;
}

Result<CameraFrame> SimCamera::Capture(Deadline) {
  const SimRobot::View view = robot_->Glimpse(options_.capture_s);
  // Rendered from where the robot is; stamped with where it believes it is.
  const double pitch = Tilt(view.pose);
  const vision::CameraPose pose =
      vision::MountedCamera(view.pose.x, view.pose.y, view.pose.yaw, options_.height_m, pitch);
  const vision::CameraPose stamped = vision::MountedCamera(
      view.believed.x, view.believed.y, view.believed.yaw, options_.height_m, pitch);
  std::vector<vision::Card> cards;
  for (const auto& o : view.objects) {
    cv::Mat picture = pictures_(o.name);
    if (picture.empty()) continue;
    const Eigen::Vector3d base(o.xy.x(), o.xy.y(), HeightAt(furniture_, o.xy));
    const double facing =
        std::atan2(view.pose.y - o.xy.y(), view.pose.x - o.xy.x()) + TurnOf(o.name);
    cards.push_back(vision::UprightCard(picture, base, facing, options_.object_width_m));
  }
  std::unique_lock lock(mutex_);
  const cv::Mat image =
      vision::Render(options_.pinhole, pose, furniture_, cards, options_.conditions, rng_);
  lock.unlock();
  SEEKD_ASSIGN_OR_RETURN(auto png, vision::EncodePng(image));
  CameraFrame f;
  f.data = std::move(png);
  f.media_type = "image/png";
  const vision::Pinhole& k = options_.pinhole;
  f.width = k.width, f.height = k.height, f.fx = k.fx, f.fy = k.fy, f.cx = k.cx, f.cy = k.cy;
  const Eigen::Quaterniond q(stamped.rotation);
  f.x = stamped.position.x(), f.y = stamped.position.y(), f.z = stamped.position.z();
  f.qx = q.x(), f.qy = q.y(), f.qz = q.z(), f.qw = q.w();
  f.stamp_s = robot_->clock()->NowS();
  return f;
}

}  // namespace seekd::hw
