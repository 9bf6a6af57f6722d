#include "seekd/hw/sim/robot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "seekd/maps/path_distance.hpp"

namespace seekd::hw {
namespace {

maps::CostmapOptions Inflated(double radius) {
  maps::CostmapOptions o;
  o.robot_radius_m = radius;
  return o;
}

maps::CostmapOptions Raw() {
  maps::CostmapOptions o;
  o.robot_radius_m = 0;
  return o;
}

std::string Format(const char* fmt, double a, double b = 0) {
  char buf[96];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

double Wrap(double a) { return std::remainder(a, 2 * M_PI); }

// Where a head that tilts points until told otherwise: 20 degrees down, as a fixed camera.
constexpr double kRestingPitchRad = 0.35;

// A grid path's corners: string-pulled to straight runs.
std::vector<Eigen::Vector2d> Corners(const std::vector<Eigen::Vector2d>& path) {
  std::vector<Eigen::Vector2d> corners = {path.front()};
  for (size_t i = 1; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path[i] - path[i - 1], b = path[i + 1] - path[i];
    if (std::abs(a.x() * b.y() - a.y() * b.x()) > 1e-9) corners.push_back(path[i]);
  }
  corners.push_back(path.back());
  return corners;
}

}  // namespace

SimRobot::SimRobot(SimWorld world, SimOptions options, Pose2D start,
                   std::shared_ptr<VirtualClock> clock)
    : world_(std::move(world)),
      options_(options),
      clock_(std::move(clock)),
      costmap_(*world_.grid, Inflated(options.robot_radius_m)),
      obstacles_(*world_.grid, Raw()),
      true_pose_(start),
      pitch_(
          std::clamp(kRestingPitchRad, options.camera_pitch_min_rad, options.camera_pitch_max_rad)),
      rng_(options.seed) {}

void SimRobot::Spend(double dt_s) {
  if (dt_s <= 0) return;
  if (options_.time_scale > 0) {
    pending_s_ += dt_s;
  } else {
    clock_->Advance(dt_s);
  }
}

SimRobot::Pacer::Pacer(SimRobot& robot) : robot_(robot) {
  std::scoped_lock lock(robot_.mutex_);
  stops_at_start_ = robot_.stops_;
}

// Spends the call's robot time in steps of at most 50 ms of wall time; waiting releases the
// mutex, so the pose and the clock can be read meanwhile. A Stop() ends the wait: a navigation
// then ends where the robot is on its path, any other action at its end.
SimRobot::Pacer::~Pacer() {
  using Seconds = std::chrono::duration<double>;
  std::unique_lock lock(robot_.mutex_);
  double owed = 0;
  std::swap(owed, robot_.pending_s_);
  const double scale = robot_.options_.time_scale;
  const auto start = std::chrono::steady_clock::now();
  const auto end = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               Seconds(owed / std::max(scale, 1e-9)));
  double spent = 0;
  while (owed > 0 && robot_.stops_ == stops_at_start_) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= end) break;
    const double due = std::min(owed, Seconds(now - start).count() * scale);
    robot_.clock_->Advance(due - spent);
    spent = due;
    if (robot_.motion_) robot_.motion_->spent_s = spent;
    robot_.stopped_.wait_for(lock, std::min<std::chrono::steady_clock::duration>(
                                       std::chrono::milliseconds(50), end - now));
  }
  if (robot_.stops_ != stops_at_start_ && robot_.motion_) {
    // Stopped on the way: the robot stays where it is on its path; the rest is not driven.
    const Pose2D at = robot_.MotionPose();
    robot_.true_pose_ = {at.x + robot_.offset_.x(), at.y + robot_.offset_.y(), at.yaw};
  } else {
    robot_.clock_->Advance(owed - spent);
  }
  robot_.motion_.reset();
}

Pose2D SimRobot::MotionPose() const {
  const Motion& m = *motion_;
  size_t i = 1;
  while (i < m.t_s.size() && m.t_s[i] < m.spent_s) ++i;
  if (i >= m.t_s.size()) return m.poses.back();
  const double span = m.t_s[i] - m.t_s[i - 1];
  const double f = span > 0 ? std::clamp((m.spent_s - m.t_s[i - 1]) / span, 0.0, 1.0) : 1.0;
  const Pose2D& a = m.poses[i - 1];
  const Pose2D& b = m.poses[i];
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), Wrap(a.yaw + f * Wrap(b.yaw - a.yaw))};
}

double SimRobot::Normal(double sd) {
  if (!options_.noise || sd <= 0) return 0;
  return std::normal_distribution<double>(0, sd)(rng_);
}

bool SimRobot::FreeAt(const Eigen::Vector2d& p) const {
  const auto c = costmap_.CellAt(p);
  return c && costmap_.IsFree(*c);
}

double SimRobot::FreeRun(const Eigen::Vector2d& from, double yaw, double range_m) const {
  const double step = costmap_.info().resolution / 2;
  const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));
  for (double s = step; s <= range_m; s += step) {
    if (!FreeAt(from + s * dir)) return s - step;
  }
  return range_m;
}

std::optional<Eigen::Vector2d> SimRobot::NearestFree(const Eigen::Vector2d& p,
                                                     double radius_m) const {
  const double res = costmap_.info().resolution;
  std::optional<Eigen::Vector2d> best;
  for (double dy = -radius_m; dy <= radius_m; dy += res) {
    for (double dx = -radius_m; dx <= radius_m; dx += res) {
      const Eigen::Vector2d q = p + Eigen::Vector2d(dx, dy);
      if ((q - p).norm() <= radius_m && FreeAt(q) && (!best || (q - p).norm() < (*best - p).norm()))
        best = q;
    }
  }
  return best;
}

void SimRobot::Teleport(const Pose2D& pose) {
  std::scoped_lock lock(mutex_);
  true_pose_ = pose;
  offset_.setZero();
}

Pose2D SimRobot::true_pose() const {
  std::scoped_lock lock(mutex_);
  return true_pose_;
}

SimStats SimRobot::stats() const {
  std::scoped_lock lock(mutex_);
  return stats_;
}

std::vector<std::string> SimRobot::actions() const {
  std::scoped_lock lock(mutex_);
  return {actions_.begin(), actions_.end()};
}

void SimRobot::Record(std::string action) {
  actions_.push_back(std::move(action));
  if (actions_.size() > kKeptActions) actions_.pop_front();
}

Result<Pose2D> SimRobot::GetPose(Deadline) {
  std::scoped_lock lock(mutex_);
  if (motion_) return MotionPose();
  return Believed();
}

Pose2D SimRobot::Believed() const {
  return {true_pose_.x - offset_.x(), true_pose_.y - offset_.y(), true_pose_.yaw};
}

Status SimRobot::NavigateTo(const Pose2D& goal, Deadline, std::stop_token stop) {
  Pacer pace(*this);  // declared before the lock: pauses after it is released
  std::scoped_lock lock(mutex_);
  Record(Format("navigate %.2f %.2f", goal.x, goal.y));
  Eigen::Vector2d believed = true_pose_.xy() - offset_;
  // A robot that believes it stands in a blocked cell first steps to the nearest free cell
  // within 0.5 m, as a navigation stack's recovery would.
  if (!FreeAt(believed)) {
    const auto escape = NearestFree(believed, 0.5);
    if (!escape)
      return Status(StatusCode::kAborted, "the robot is stuck: no free cell within 0.5 m");
    believed = *escape;
  }
  // The navigation stack plans in the believed frame; the robot really moves by the same path
  // shifted by the localisation offset.
  if (!workspace_) workspace_ = std::make_shared<maps::SearchWorkspace>(costmap_);
  const maps::DistanceField field(costmap_, believed, {goal.xy()}, {}, workspace_);
  const auto length = field.To(goal.xy());
  if (!length) {
    return Status::FailedPrecondition(Format("no path to (%.2f, %.2f)", goal.x, goal.y));
  }
  auto path = field.PathTo(goal.xy());
  path.front() = believed;
  path.back() = goal.xy();
  // Rotate and drive along the path's corners.
  auto motion = MotionAlong(Corners(path), goal, stop);
  if (!motion) return Status(StatusCode::kCancelled, "navigation cancelled");
  stats_.distance_m += *length;
  const double time = motion->t_s.back() + Drift(*length);
  const Eigen::Vector2d arrived = goal.xy() + offset_;
  Spend(time);
  if (!FreeAt(arrived)) {
    // The goal shifted by the offset lies in an obstacle: the robot stops short.
    Record("navigation aborted");
    return Status(
        StatusCode::kAborted,
        Format("could not reach (%.2f, %.2f): the robot is mis-localised", goal.x, goal.y));
  }
  true_pose_ = {arrived.x(), arrived.y(), goal.yaw};
  if (options_.time_scale > 0) motion_ = std::move(*motion);
  return Status::Ok();
}

std::optional<SimRobot::Motion> SimRobot::MotionAlong(const std::vector<Eigen::Vector2d>& corners,
                                                      const Pose2D& goal,
                                                      std::stop_token stop) const {
  // The motion's timeline: a turn to each run's heading, then the run.
  Motion motion{{0}, {{corners.front().x(), corners.front().y(), true_pose_.yaw}}};
  auto reach = [&](const Eigen::Vector2d& xy, double yaw, double dt_s) {
    motion.t_s.push_back(motion.t_s.back() + dt_s);
    motion.poses.push_back({xy.x(), xy.y(), yaw});
  };
  for (size_t i = 1; i < corners.size(); ++i) {
    if (stop.stop_requested()) return std::nullopt;
    const Eigen::Vector2d d = corners[i] - corners[i - 1];
    if (d.norm() < 1e-9) continue;
    const double heading = std::atan2(d.y(), d.x());
    reach(corners[i - 1], heading,
          std::abs(Wrap(heading - motion.poses.back().yaw)) / options_.max_angular_rps);
    reach(corners[i], heading, d.norm() / options_.max_linear_mps);
  }
  reach(goal.xy(), goal.yaw,
        std::abs(Wrap(goal.yaw - motion.poses.back().yaw)) / options_.max_angular_rps);
  return motion;
}

// Drift grows with the distance, and the localiser corrects part of the error on the way; a
// loss costs a recovery and leaves an offset.
double SimRobot::Drift(double length_m) {
  offset_ *= std::exp(-options_.correction_per_m * length_m);
  offset_ += Eigen::Vector2d(Normal(options_.drift_per_m * std::sqrt(length_m)),
                             Normal(options_.drift_per_m * std::sqrt(length_m)));
  if (!options_.noise ||
      !std::bernoulli_distribution(1 - std::exp(-options_.loss_per_m * length_m))(rng_))
    return 0;
  ++stats_.localisation_losses;
  Record("localisation lost");
  offset_ +=
      Eigen::Vector2d(Normal(options_.recovery_offset_m), Normal(options_.recovery_offset_m));
  return options_.recovery_s;
}

Status SimRobot::Rotate(double angle_rad, Deadline) {
  Pacer pace(*this);  // declared before the lock: pauses after it is released
  std::scoped_lock lock(mutex_);
  Record(Format("rotate %.3f", angle_rad));
  true_pose_.yaw = Wrap(true_pose_.yaw + angle_rad + Normal(0.02));
  // A full turn in place shows the localiser the whole room: it re-localises.
  if (std::abs(angle_rad) >= 2 * M_PI - 0.1) offset_ *= options_.relocalise_keep;
  Spend(std::abs(angle_rad) / options_.max_angular_rps);
  return Status::Ok();
}

Status SimRobot::DriveStraight(double distance_m, Deadline) {
  Pacer pace(*this);  // declared before the lock: pauses after it is released
  std::scoped_lock lock(mutex_);
  Record(Format("drive %.2f", distance_m));
  // Backwards (distance_m < 0) is checked for obstacles as forwards is: no motion enters a
  // blocked cell.
  const double heading = distance_m < 0 ? true_pose_.yaw + M_PI : true_pose_.yaw;
  const double wanted = std::abs(distance_m);
  const double free = FreeRun(true_pose_.xy(), heading, wanted);
  const double moved = std::min(free, wanted);
  true_pose_.x += moved * std::cos(heading);
  true_pose_.y += moved * std::sin(heading);
  stats_.distance_m += moved;
  offset_ *= std::exp(-options_.correction_per_m * moved);
  offset_ += Eigen::Vector2d(Normal(options_.drift_per_m * std::sqrt(moved)),
                             Normal(options_.drift_per_m * std::sqrt(moved)));
  Spend(moved / options_.max_linear_mps);
  if (moved + 1e-9 < wanted) {
    Record("obstructed");
    return Status(StatusCode::kAborted, Format("obstructed after %.2f m", moved));
  }
  return Status::Ok();
}

Status SimRobot::ApproachSurface(double distance_m, Deadline) {
  Pacer pace(*this);  // declared before the lock: pauses after it is released
  std::scoped_lock lock(mutex_);
  Record(Format("approach %.2f", distance_m));
  // The surface is the first obstacle cell along the heading.
  const double step = obstacles_.info().resolution / 2;
  const Eigen::Vector2d dir(std::cos(true_pose_.yaw), std::sin(true_pose_.yaw));
  const double reach = options_.robot_radius_m + options_.sensor_range_m;
  double surface = -1;
  for (double s = step; s <= reach; s += step) {
    const auto c = obstacles_.CellAt(true_pose_.xy() + s * dir);
    if (!c || obstacles_.IsObstacle(*c)) {
      surface = s;
      break;
    }
  }
  if (surface < 0) return Status::FailedPrecondition("no surface within sensor range ahead");
  // Move so that the robot's front is distance_m from the surface, as far as it fits (backing
  // away when it is too close, as far as it fits behind).
  const double wanted = surface - options_.robot_radius_m - distance_m;
  double moved = 0;
  if (wanted > 0) {
    moved = std::min(wanted, FreeRun(true_pose_.xy(), true_pose_.yaw, wanted));
  } else if (wanted < 0) {
    moved = -std::min(-wanted, FreeRun(true_pose_.xy(), true_pose_.yaw + M_PI, -wanted));
  }
  true_pose_.x += moved * dir.x();
  true_pose_.y += moved * dir.y();
  stats_.distance_m += std::abs(moved);
  Spend(std::abs(moved) / options_.max_linear_mps);
  return Status::Ok();
}

Result<bool> SimRobot::ObstructionAhead(double range_m, Deadline) {
  std::scoped_lock lock(mutex_);
  return FreeRun(true_pose_.xy(), true_pose_.yaw, range_m) + 1e-9 < range_m;
}

Status SimRobot::Stop() {
  {
    std::scoped_lock lock(mutex_);
    ++stops_;
    Record("stop");
  }
  stopped_.notify_all();
  return Status::Ok();
}

double DetectionProbability(const std::vector<DetectionPoint>& curve, double width_share) {
  if (width_share <= curve.front().width_share) return curve.front().probability;
  for (size_t i = 1; i < curve.size(); ++i) {
    const DetectionPoint& a = curve[i - 1];
    const DetectionPoint& b = curve[i];
    if (width_share > b.width_share) continue;
    const double t = (width_share - a.width_share) / (b.width_share - a.width_share);
    return a.probability + t * (b.probability - a.probability);
  }
  return curve.back().probability;
}

double SimRobot::DetectProbability(const SimObject& object) const {
  if (options_.detection_curve.empty()) return options_.detect_probability;
  const double d = std::max(0.05, (object.xy - true_pose_.xy()).norm());
  const double frame_width = 2 * d * std::tan(options_.camera_fov_rad / 2);
  return DetectionProbability(options_.detection_curve, options_.object_width_m / frame_width);
}

maps::CameraModel CameraModelOf(const SimOptions& options) {
  maps::CameraModel camera;
  camera.mount_height_m = options.camera_height_m;
  camera.pitch_min_rad = options.camera_pitch_min_rad;
  camera.pitch_max_rad = options.camera_pitch_max_rad;
  camera.horizontal_fov_rad = options.camera_fov_rad;
  camera.vertical_fov_rad = options.camera_vertical_fov_rad;
  camera.range_m = options.camera_range_m;
  return camera;
}

Status SimRobot::TiltCamera(double pitch_rad, Deadline) {
  Pacer pace(*this);  // declared before the lock: pauses after it is released
  std::scoped_lock lock(mutex_);
  const double lo = options_.camera_pitch_min_rad, hi = options_.camera_pitch_max_rad;
  if (hi - lo < 1e-9)
    return Status(StatusCode::kUnimplemented, "this robot's camera does not tilt");
  if (!(pitch_rad >= lo - 1e-9 && pitch_rad <= hi + 1e-9)) {
    return Status::InvalidArgument(Format("pitch %.3f rad is outside the head's range", pitch_rad) +
                                   Format(" [%.3f, %.3f] rad", lo, hi));
  }
  Record(Format("tilt %.2f", pitch_rad));
  const double turn = std::abs(pitch_rad - pitch_);
  pitch_ = std::clamp(pitch_rad, lo, hi);
  Spend(turn / options_.tilt_rps);
  return Status::Ok();
}

double SimRobot::pitch() const {
  std::scoped_lock lock(mutex_);
  return pitch_;
}

std::optional<bool> SimRobot::SeenOnLevel(const SimObject& object) const {
  if (!object.height_m) return std::nullopt;
  for (size_t i = 0; i < world_.furniture.size() && i < world_.levels.size(); ++i) {
    const maps::LevelStack& stack = world_.levels[i];
    if (stack.empty() || !maps::ContainsEvenOdd(world_.furniture[i], object.xy)) continue;
    return maps::Sees(CameraModelOf(options_), true_pose_, pitch_, stack,
                      maps::NearestLevel(stack, *object.height_m), object.xy);
  }
  return std::nullopt;
}

bool SimRobot::InView(const SimObject& object) const {
  const Eigen::Vector2d eye = true_pose_.xy();
  const Eigen::Vector2d to = object.xy - eye;
  const double d = to.norm();
  if (d > options_.camera_range_m) return false;
  if (std::abs(Wrap(std::atan2(to.y(), to.x()) - true_pose_.yaw)) > options_.camera_fov_rad / 2)
    return false;
  // Walls block the view; furniture does not (the objects lie on it).
  const double step = obstacles_.info().resolution / 2;
  for (double s = step; s < d; s += step) {
    const Eigen::Vector2d p = eye + s * to / d;
    const auto c = obstacles_.CellAt(p);
    if (!c || !obstacles_.IsObstacle(*c)) continue;
    const bool on_furniture =
        std::any_of(world_.furniture.begin(), world_.furniture.end(), [&](const auto& f) {
          return maps::ContainsEvenOdd(f, p) ||
                 maps::PointPolygonDistance(f, p) < 2 * obstacles_.info().resolution;
        });
    if (!on_furniture) return false;
  }
  return SeenOnLevel(object).value_or(true);
}

SimRobot::View SimRobot::Glimpse(double take_s) {
  Pacer pace(*this);
  std::scoped_lock lock(mutex_);
  Record("capture");
  ++stats_.looks;
  const bool tilts = options_.camera_pitch_max_rad - options_.camera_pitch_min_rad > 1e-9;
  View view{true_pose_, Believed(), {}, options_.camera_height_m, pitch_, tilts};
  for (const auto& object : world_.objects) {
    if (InView(object)) view.objects.push_back(object);
  }
  Spend(take_s);
  return view;
}

Result<std::vector<Detection>> SimRobot::Look(const std::vector<std::string>& targets,
                                              double budget_s) {
  Pacer pace(*this);  // declared before the lock: pauses after it is released
  std::scoped_lock lock(mutex_);
  Record("detect");
  ++stats_.looks;
  // What the robot sees, it places from where it believes it is: the object's offset from the
  // true pose, laid off from the believed one (the localisation error goes into the sighting).
  std::vector<Detection> out;
  const Pose2D believed = Believed();
  const Eigen::Vector2d eye = believed.xy();
  for (const auto& object : world_.objects) {
    if (std::find(targets.begin(), targets.end(), object.name) == targets.end()) continue;
    if (!InView(object)) continue;
    if (options_.noise && !std::bernoulli_distribution(DetectProbability(object))(rng_)) continue;
    out.push_back({object.name,
                   options_.noise ? std::uniform_real_distribution<double>(0.7, 0.98)(rng_) : 0.9,
                   object.xy - offset_ + Eigen::Vector2d(Normal(0.03), Normal(0.03)),
                   {},
                   {},
                   {},
                   object.height_m});
  }
  if (options_.noise && !targets.empty() &&
      std::bernoulli_distribution(options_.false_alarm_rate)(rng_)) {
    const std::string& ghost = targets[rng_() % targets.size()];
    out.push_back(
        {ghost, std::uniform_real_distribution<double>(0.3, 0.5)(rng_),
         eye + 1.0 * Eigen::Vector2d(std::cos(true_pose_.yaw), std::sin(true_pose_.yaw))});
  }
  Spend(out.empty() ? budget_s : std::min(budget_s, options_.detect_time_s));
  return out;
}

Result<std::vector<Detection>> SimDetector::Detect(const std::vector<std::string>& targets,
                                                   double budget_s, Deadline) {
  return robot_->Look(targets, budget_s);
}

}  // namespace seekd::hw
