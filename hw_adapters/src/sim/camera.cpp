#include "seekd/hw/sim/camera.hpp"

#include <cmath>
#include <limits>

#include "seekd/maps/polygon.hpp"
#include "seekd/vision/codec.hpp"

namespace seekd::hw {
namespace {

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
    const Eigen::Vector2d q = maps::NearestOnBoundary(s.polygon, robot.xy());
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
  // A head that tilts points where the search pointed it; a fixed one at the furniture ahead.
  const double height = view.tilts ? view.camera_height_m : options_.height_m;
  const double pitch = view.tilts ? view.pitch_rad : Tilt(view.pose);
  const vision::CameraPose pose =
      vision::MountedCamera(view.pose.x, view.pose.y, view.pose.yaw, height, pitch);
  const vision::CameraPose stamped =
      vision::MountedCamera(view.believed.x, view.believed.y, view.believed.yaw, height, pitch);
  std::vector<vision::Card> cards;
  for (const auto& o : view.objects) {
    cv::Mat picture = pictures_(o.name);
    if (picture.empty()) continue;
    // On its level when it has a height, else on the top of what it lies on.
    const Eigen::Vector3d base(o.xy.x(), o.xy.y(), o.height_m.value_or(HeightAt(furniture_, o.xy)));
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
