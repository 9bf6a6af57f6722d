#include "mock_robot.hpp"

#include <cmath>
#include <cstdio>
#include <thread>

namespace seekd::hw {
namespace {

std::string Format(const char* fmt, double a, double b = 0) {
  char buf[96];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

void MockRobot::Script(const std::string& kind, std::vector<ScriptedOutcome> outcomes) {
  std::scoped_lock lock(mutex_);
  auto& q = script_[kind];
  q.insert(q.end(), outcomes.begin(), outcomes.end());
}

std::vector<std::string> MockRobot::calls() const {
  std::scoped_lock lock(mutex_);
  return calls_;
}

ScriptedOutcome MockRobot::Next(const std::string& kind, std::string call) {
  ScriptedOutcome outcome;
  std::unique_lock lock(mutex_);
  calls_.push_back(std::move(call));
  auto& q = script_[kind];
  if (!q.empty()) {
    outcome = q.front();
    q.pop_front();
  }
  if (outcome.stall_s > 0) {
    const std::uint64_t stops = stops_;
    if (stopped_.wait_for(lock, std::chrono::duration<double>(outcome.stall_s),
                          [&] { return stops_ != stops; })) {
      outcome.status = Status(StatusCode::kCancelled, "stopped");
    }
  }
  return outcome;
}

Result<Pose2D> MockRobot::GetPose(Deadline) {
  {
    std::scoped_lock lock(mutex_);
    auto& q = script_["pose"];
    if (q.empty()) return pose_;
  }
  const ScriptedOutcome o = Next("pose", "pose");
  if (!o.status.ok()) return o.status;
  std::scoped_lock lock(mutex_);
  return pose_;
}

Status MockRobot::NavigateTo(const Pose2D& goal, Deadline, std::stop_token) {
  const ScriptedOutcome o = Next("navigate", Format("navigate %.2f %.2f", goal.x, goal.y));
  if (o.status.ok()) {
    std::scoped_lock lock(mutex_);
    pose_ = goal;
  }
  return o.status;
}

Status MockRobot::Rotate(double angle_rad, Deadline) {
  const ScriptedOutcome o = Next("rotate", Format("rotate %.3f", angle_rad));
  if (o.status.ok()) {
    std::scoped_lock lock(mutex_);
    pose_.yaw = std::remainder(pose_.yaw + angle_rad, 2 * M_PI);
  }
  return o.status;
}

Status MockRobot::DriveStraight(double distance_m, Deadline) {
  const ScriptedOutcome o = Next("drive", Format("drive %.2f", distance_m));
  if (o.status.ok()) {
    std::scoped_lock lock(mutex_);
    pose_.x += distance_m * std::cos(pose_.yaw);
    pose_.y += distance_m * std::sin(pose_.yaw);
  }
  return o.status;
}

Status MockRobot::ApproachSurface(double distance_m, Deadline) {
  return Next("approach", Format("approach %.2f", distance_m)).status;
}

Status MockRobot::TiltCamera(double pitch_rad, Deadline) {
  return Next("tilt", Format("tilt %.2f", pitch_rad)).status;
}

Result<bool> MockRobot::ObstructionAhead(double range_m, Deadline) {
  const ScriptedOutcome o = Next("obstruction", Format("obstruction %.2f", range_m));
  if (o.status.code() == StatusCode::kAborted) return true;
  if (!o.status.ok()) return o.status;
  return false;
}

Status MockRobot::Stop() {
  {
    std::scoped_lock lock(mutex_);
    calls_.push_back("stop");
    ++stops_;
  }
  stopped_.notify_all();
  return Status::Ok();
}

void MockDetector::Script(std::vector<std::vector<Detection>> looks) {
  std::scoped_lock lock(mutex_);
  script_.insert(script_.end(), looks.begin(), looks.end());
}

void MockDetector::PlaceObject(std::shared_ptr<MockRobot> robot, std::string object,
                               Eigen::Vector2d where, double radius_m) {
  std::scoped_lock lock(mutex_);
  robot_ = std::move(robot);
  placed_.push_back({std::move(object), where, radius_m});
}

int MockDetector::looks() const {
  std::scoped_lock lock(mutex_);
  return looks_;
}

Result<std::vector<Detection>> MockDetector::Detect(const std::vector<std::string>& targets, double,
                                                    Deadline deadline) {
  std::shared_ptr<MockRobot> robot;
  std::vector<Placed> placed;
  {
    std::scoped_lock lock(mutex_);
    ++looks_;
    if (!script_.empty()) {
      auto out = script_.front();
      script_.pop_front();
      return out;
    }
    robot = robot_;
    placed = placed_;
  }
  std::vector<Detection> out;
  if (!robot) return out;
  auto pose = robot->GetPose(deadline);
  if (!pose.ok()) return pose.status();
  for (const auto& p : placed) {
    const bool wanted = std::find(targets.begin(), targets.end(), p.object) != targets.end();
    if (wanted && (pose->xy() - p.where).norm() <= p.radius_m)
      out.push_back({p.object, 0.9, p.where});
  }
  return out;
}

}  // namespace seekd::hw
