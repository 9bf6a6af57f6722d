// Compiled as C++17 (see ros1_backend.hpp).
#include "ros1_backend.hpp"

#include <actionlib/client/simple_action_client.h>
#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <optional>

namespace seekd::ros1 {
namespace {

enum Code {
  kOk = 0,
  kCancelled = 1,
  kDeadline = 4,
  kPrecondition = 9,
  kAborted = 10,
  kInternal = 13,
  kUnavailable = 14
};

double Wrap(double a) { return std::remainder(a, 2 * M_PI); }

std::unique_ptr<ros::AsyncSpinner> spinner;

}  // namespace

Settings StartRos(int& argc, char** argv) {
  ros::init(argc, argv, "seekd_ros1_driver", ros::init_options::NoSigintHandler);
  ros::NodeHandle p("~");
  Settings s;
  Options& r = s.robot;
  p.param<std::string>("listen", s.listen, s.listen);
  p.param<std::string>("robot_id", s.robot_id, s.robot_id);
  p.param<std::string>("tls_cert", s.tls_cert, "");
  p.param<std::string>("tls_key", s.tls_key, "");
  p.param("camera_height_m", s.camera.height_m, s.camera.height_m);
  p.param("camera_pitch_deg", s.camera.pitch_deg, s.camera.pitch_deg);
  p.param("camera_hfov_deg", s.camera.horizontal_fov_deg, s.camera.horizontal_fov_deg);
  p.param("camera_vfov_deg", s.camera.vertical_fov_deg, s.camera.vertical_fov_deg);
  p.param("camera_range_m", s.camera.range_m, s.camera.range_m);
  p.param<std::string>("map_frame", r.map_frame, r.map_frame);
  p.param<std::string>("base_frame", r.base_frame, r.base_frame);
  p.param<std::string>("move_base", r.move_base, r.move_base);
  p.param<std::string>("cmd_vel", r.cmd_vel, r.cmd_vel);
  p.param<std::string>("odom", r.odom, r.odom);
  p.param<std::string>("scan", r.scan, r.scan);
  p.param<std::string>("image", r.image, r.image);
  p.param<std::string>("camera_info", r.camera_info, r.camera_info);
  p.param("linear_mps", r.linear_mps, r.linear_mps);
  p.param("angular_rps", r.angular_rps, r.angular_rps);
  p.param("footprint_radius_m", r.footprint_radius_m, r.footprint_radius_m);
  p.param("control_hz", r.control_hz, r.control_hz);
  spinner = std::make_unique<ros::AsyncSpinner>(2);
  spinner->start();
  return s;
}

void StopRos() {
  if (spinner) spinner->stop();
  ros::shutdown();
}

double RosNowS() { return ros::Time::now().toSec(); }

struct Backend::Impl {
  struct Odom {
    double x = 0, y = 0, yaw = 0;
  };
  using Done = std::function<std::optional<Outcome>(double travelled, double turned)>;

  explicit Impl(Options o)
      : options(std::move(o)), move_base(nh, options.move_base, false), listener(tf, nh) {
    cmd_vel = nh.advertise<geometry_msgs::Twist>(options.cmd_vel, 1);
    odom_sub = nh.subscribe(options.odom, 10, &Impl::OnOdom, this);
    scan_sub = nh.subscribe(options.scan, 1, &Impl::OnScan, this);
    image_sub = nh.subscribe(options.image, 1, &Impl::OnImage, this);
    info_sub = nh.subscribe(options.camera_info, 1, &Impl::OnInfo, this);
  }

  void OnOdom(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    odom = Odom{m->pose.pose.position.x, m->pose.pose.position.y,
                tf2::getYaw(m->pose.pose.orientation)};
  }
  void OnScan(const sensor_msgs::LaserScan::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    scan = m;
  }
  void OnImage(const sensor_msgs::Image::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    image = m;
  }
  void OnInfo(const sensor_msgs::CameraInfo::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    info = m;
  }

  std::optional<Odom> LatestOdom() {
    std::lock_guard<std::mutex> lock(mutex);
    return odom;
  }

  void Publish(double linear, double angular) {
    geometry_msgs::Twist t;
    t.linear.x = linear;
    t.angular.z = angular;
    cmd_vel.publish(t);
  }

  // The nearest scan return ahead within the robot's width (x forward); nullopt when none.
  Outcome FreeAhead(std::optional<double>& nearest) {
    sensor_msgs::LaserScan::ConstPtr s;
    {
      std::lock_guard<std::mutex> lock(mutex);
      s = scan;
    }
    if (!s) return {kUnavailable, "no laser scan on " + options.scan + " yet"};
    nearest.reset();
    for (size_t i = 0; i < s->ranges.size(); ++i) {
      const double r = s->ranges[i];
      if (!std::isfinite(r) || r < s->range_min || r > s->range_max) continue;
      const double a = s->angle_min + static_cast<double>(i) * s->angle_increment;
      const double x = r * std::cos(a), y = r * std::sin(a);
      if (x > 0 && std::abs(y) <= options.footprint_radius_m && (!nearest || x < *nearest)) {
        nearest = x;
      }
    }
    return {};
  }

  // Publishes the twist at control_hz until `done` says how it ended; zero twist after.
  Outcome Drive(double linear, double angular, double timeout_s, const Done& done) {
    const auto start = LatestOdom();
    if (!start) return {kUnavailable, "no odometry on " + options.odom + " yet"};
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(timeout_s));
    Odom last = *start;
    double turned = 0;
    const std::uint64_t stops_at_start = stops.load();
    ros::WallRate rate(options.control_hz);
    Outcome outcome;
    while (true) {
      const Odom now = LatestOdom().value_or(last);
      turned += std::abs(Wrap(now.yaw - last.yaw));
      last = now;
      const double travelled = std::hypot(now.x - start->x, now.y - start->y);
      if (auto d = done(travelled, turned)) {
        outcome = *d;
        break;
      }
      if (stops.load() != stops_at_start) {
        outcome = {kCancelled, "stopped"};
        break;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        outcome = {kDeadline, "the motion did not end in time"};
        break;
      }
      Publish(linear, angular);
      rate.sleep();
    }
    Publish(0, 0);
    return outcome;
  }

  Outcome Transform(const std::string& frame, double timeout_s,
                    geometry_msgs::TransformStamped& out) {
    try {
      out = tf.lookupTransform(options.map_frame, frame, ros::Time(0),
                               ros::Duration(std::clamp(timeout_s, 0.0, 1.0)));
      return {};
    } catch (const tf2::TransformException& e) {
      return {kUnavailable, "no transform " + options.map_frame + " -> " + frame + ": " + e.what()};
    }
  }

  Options options;
  ros::NodeHandle nh;
  actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction> move_base;
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener;
  ros::Publisher cmd_vel;
  ros::Subscriber odom_sub, scan_sub, image_sub, info_sub;
  std::mutex mutex;
  std::optional<Odom> odom;
  sensor_msgs::LaserScan::ConstPtr scan;
  sensor_msgs::Image::ConstPtr image;
  sensor_msgs::CameraInfo::ConstPtr info;
  std::atomic<std::uint64_t> stops{0};
};

Backend::Backend(Options options) : impl_(std::make_unique<Impl>(std::move(options))) {}
Backend::~Backend() = default;

Outcome Backend::GetPose(Pose& out, double timeout_s) {
  geometry_msgs::TransformStamped t;
  Outcome o = impl_->Transform(impl_->options.base_frame, timeout_s, t);
  if (!o.ok()) return o;
  out = {t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation)};
  return {};
}

Outcome Backend::Navigate(const Pose& goal, double timeout_s,
                          const std::function<bool()>& stopped) {
  auto& mb = impl_->move_base;
  if (!mb.waitForServer(ros::Duration(std::clamp(timeout_s, 0.01, 5.0)))) {
    return {kUnavailable, "no move_base action server at " + impl_->options.move_base};
  }
  move_base_msgs::MoveBaseGoal g;
  g.target_pose.header.frame_id = impl_->options.map_frame;
  g.target_pose.header.stamp = ros::Time::now();
  g.target_pose.pose.position.x = goal.x;
  g.target_pose.pose.position.y = goal.y;
  g.target_pose.pose.orientation.z = std::sin(goal.yaw / 2);
  g.target_pose.pose.orientation.w = std::cos(goal.yaw / 2);
  const std::uint64_t stops_at_start = impl_->stops.load();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  mb.sendGoal(g);
  while (!mb.waitForResult(ros::Duration(0.05))) {
    if (stopped() || impl_->stops.load() != stops_at_start) {
      mb.cancelGoal();
      return {kCancelled, "navigation stopped"};
    }
    if (ros::WallTime::now() > deadline) {
      mb.cancelGoal();
      return {kDeadline, "move_base did not reach the goal in time"};
    }
  }
  const auto state = mb.getState();
  const std::string text = state.getText().empty() ? state.toString() : state.getText();
  using S = actionlib::SimpleClientGoalState;
  switch (state.state_) {
    case S::SUCCEEDED:
      return {};
    case S::REJECTED:
      return {kPrecondition, "move_base rejected the goal: " + text};
    case S::PREEMPTED:
    case S::RECALLED:
      return {kCancelled, "move_base preempted the goal: " + text};
    default:
      return {kAborted, "move_base aborted the goal: " + text};
  }
}

Outcome Backend::Rotate(double angle_rad, double timeout_s) {
  const double tolerance = 0.02;  // rad
  return impl_->Drive(0, std::copysign(impl_->options.angular_rps, angle_rad), timeout_s,
                      [&](double, double turned) -> std::optional<Outcome> {
                        if (turned >= std::abs(angle_rad) - tolerance) return Outcome{};
                        return std::nullopt;
                      });
}

Outcome Backend::DriveStraight(double distance_m, double timeout_s) {
  const double tolerance = 0.01;  // m
  const double radius = impl_->options.footprint_radius_m;
  return impl_->Drive(std::copysign(impl_->options.linear_mps, distance_m), 0, timeout_s,
                      [&](double travelled, double) -> std::optional<Outcome> {
                        if (travelled >= std::abs(distance_m) - tolerance) return Outcome{};
                        if (distance_m <= 0) return std::nullopt;
                        std::optional<double> free;
                        if (Outcome o = impl_->FreeAhead(free); !o.ok()) return o;
                        if (free && *free < distance_m - travelled + radius) {
                          return Outcome{kAborted, "obstructed"};
                        }
                        return std::nullopt;
                      });
}

Outcome Backend::ApproachSurface(double distance_m, double timeout_s) {
  std::optional<double> free;
  if (Outcome o = impl_->FreeAhead(free); !o.ok()) return o;
  if (!free) return {kPrecondition, "no surface ahead in sensor range"};
  const double radius = impl_->options.footprint_radius_m;
  return impl_->Drive(impl_->options.linear_mps, 0, timeout_s,
                      [&](double, double) -> std::optional<Outcome> {
                        std::optional<double> now;
                        if (Outcome o = impl_->FreeAhead(now); !o.ok()) return o;
                        if (!now || *now <= distance_m + radius) return Outcome{};
                        return std::nullopt;
                      });
}

Outcome Backend::ObstructionAhead(double range_m, bool& obstructed) {
  std::optional<double> free;
  if (Outcome o = impl_->FreeAhead(free); !o.ok()) return o;
  obstructed = free && *free <= range_m + impl_->options.footprint_radius_m;
  return {};
}

Outcome Backend::Stop() {
  ++impl_->stops;
  impl_->move_base.cancelAllGoals();
  impl_->Publish(0, 0);
  return {};
}

namespace {

// The protocol's camera pose is the optical frame's (x right, y down, z forward in the image).
// REP 103 names such frames `*_optical_frame`; an image stamped with any other frame is taken
// as a body frame (x forward, y left, z up, as base_link) and turned by REP 103's fixed
// rotation from body to optical axes (roll -pi/2, yaw -pi/2).
tf2::Quaternion OpticalOrientation(const std::string& frame_id,
                                   const geometry_msgs::Quaternion& map_frame) {
  const tf2::Quaternion q(map_frame.x, map_frame.y, map_frame.z, map_frame.w);
  const std::string suffix = "_optical_frame";
  const bool optical = frame_id.size() >= suffix.size() &&
                       frame_id.compare(frame_id.size() - suffix.size(), suffix.size(), suffix) == 0;
  if (optical) return q.normalized();
  return (q * tf2::Quaternion(-0.5, 0.5, -0.5, 0.5)).normalized();
}

}  // namespace

Outcome Backend::Capture(Frame& out, double timeout_s) {
  sensor_msgs::Image::ConstPtr image;
  sensor_msgs::CameraInfo::ConstPtr info;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    image = impl_->image;
    info = impl_->info;
  }
  if (!image) return {kUnavailable, "no image on " + impl_->options.image + " yet"};
  try {
    std::vector<unsigned char> png;
    cv::imencode(".png", cv_bridge::toCvShare(image, "bgr8")->image, png);
    out.png.assign(png.begin(), png.end());
  } catch (const std::exception& e) {
    return {kInternal, std::string("cannot convert the image: ") + e.what()};
  }
  out.width = static_cast<int>(image->width);
  out.height = static_cast<int>(image->height);
  if (info) {
    out.fx = info->K[0];
    out.fy = info->K[4];
    out.cx = info->K[2];
    out.cy = info->K[5];
  }
  out.stamp_s = image->header.stamp.toSec();
  geometry_msgs::TransformStamped t;
  if (Outcome o = impl_->Transform(image->header.frame_id, timeout_s, t); !o.ok()) return o;
  out.x = t.transform.translation.x;
  out.y = t.transform.translation.y;
  out.z = t.transform.translation.z;
  const tf2::Quaternion q = OpticalOrientation(image->header.frame_id, t.transform.rotation);
  out.qx = q.x();
  out.qy = q.y();
  out.qz = q.z();
  out.qw = q.w();
  return {};
}

}  // namespace seekd::ros1
