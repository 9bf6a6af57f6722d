#include "seekd/hw/vision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <spdlog/spdlog.h>

#include "seekd/maps/polygon.hpp"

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

VisionDetector::VisionDetector(Camera::Ptr camera, ModelSource models,
                               std::vector<vision::Surface> furniture,
                               VisionDetectorOptions options)
    : camera_(std::move(camera)),
      models_(std::move(models)),
      furniture_(std::move(furniture)),
      options_(options),
      recogniser_(options.recogniser) {}

Eigen::Vector2d VisionDetector::Locate(const CameraFrame& frame, cv::Point2f pixel) const {
  const vision::CameraPose pose = PoseOf(frame);
  if (auto xy = PlaceOnFurniture(PinholeOf(frame), pose, pixel, furniture_)) return *xy;
  // No furniture to put it on: a metre ahead of the camera.
  const Eigen::Vector3d ahead = pose.rotation.col(2);
  return pose.position.head<2>() + ahead.head<2>().normalized();
}

Result<std::vector<Detection>> VisionDetector::Detect(const std::vector<std::string>& targets,
                                                      double, Deadline deadline) {
  auto models = models_(targets);
  if (!models.ok()) return models.status();
  if (models->empty()) return std::vector<Detection>{};
  auto frame = camera_->Capture(deadline);
  if (!frame.ok()) return frame.status();
  auto grey = vision::DecodeGrey(frame->data, options_.max_frame_pixels);
  if (!grey.ok()) return Status::Internal("the camera's frame: " + grey.status().message());
  std::vector<const vision::ObjectModel*> looked_for;
  for (const auto& m : *models) looked_for.push_back(m.get());
  std::vector<Detection> out;
  for (const auto& r : recogniser_.Find(*grey, looked_for)) {
    Detection d{r.object, r.confidence, Locate(*frame, r.foot), ""};
    const std::string label = r.object + " " + std::to_string(r.confidence).substr(0, 4);
    if (auto jpeg = vision::Snapshot(*grey, r.corners, label, options_.snapshot); jpeg.ok()) {
      d.snapshot_jpeg = std::move(jpeg).value();
    }
    out.push_back(std::move(d));
  }
  return out;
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
  auto png = vision::EncodePng(image);
  if (!png.ok()) return png.status();
  CameraFrame f;
  f.data = std::move(png).value();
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
