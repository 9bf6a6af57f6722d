#include "ros1_robot.hpp"

namespace seekd::ros1 {
namespace {

double SecondsUntil(hw::Deadline deadline) {
  return std::max(
      0.0, std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count());
}

Status StatusOf(const Outcome& o) {
  return o.ok() ? Status::Ok() : Status(static_cast<StatusCode>(o.code), o.message);
}

}  // namespace

Result<Pose2D> Ros1Robot::GetPose(hw::Deadline deadline) {
  Pose p;
  SEEKD_RETURN_IF_ERROR(StatusOf(backend_.GetPose(p, SecondsUntil(deadline))));
  return Pose2D{p.x, p.y, p.yaw};
}

Status Ros1Robot::NavigateTo(const Pose2D& goal, hw::Deadline deadline, std::stop_token stop) {
  return StatusOf(backend_.Navigate({goal.x, goal.y, goal.yaw}, SecondsUntil(deadline),
                                    [&stop] { return stop.stop_requested(); }));
}

Status Ros1Robot::Rotate(double angle_rad, hw::Deadline deadline) {
  return StatusOf(backend_.Rotate(angle_rad, SecondsUntil(deadline)));
}

Status Ros1Robot::DriveStraight(double distance_m, hw::Deadline deadline) {
  return StatusOf(backend_.DriveStraight(distance_m, SecondsUntil(deadline)));
}

Status Ros1Robot::ApproachSurface(double distance_m, hw::Deadline deadline) {
  return StatusOf(backend_.ApproachSurface(distance_m, SecondsUntil(deadline)));
}

Result<bool> Ros1Robot::ObstructionAhead(double range_m, hw::Deadline) {
  bool obstructed = false;
  SEEKD_RETURN_IF_ERROR(StatusOf(backend_.ObstructionAhead(range_m, obstructed)));
  return obstructed;
}

Status Ros1Robot::Stop() { return StatusOf(backend_.Stop()); }

Result<hw::CameraFrame> Ros1Robot::Capture(hw::Deadline deadline) {
  Frame f;
  SEEKD_RETURN_IF_ERROR(StatusOf(backend_.Capture(f, SecondsUntil(deadline))));
  hw::CameraFrame out;
  out.data = std::move(f.png);
  out.media_type = "image/png";
  out.width = f.width;
  out.height = f.height;
  out.fx = f.fx, out.fy = f.fy, out.cx = f.cx, out.cy = f.cy;
  out.x = f.x, out.y = f.y, out.z = f.z;
  out.qx = f.qx, out.qy = f.qy, out.qz = f.qz, out.qw = f.qw;
  out.stamp_s = f.stamp_s;
  return out;
}

}  // namespace seekd::ros1
