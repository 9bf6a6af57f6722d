#pragma once
// The ROS 1 backend (ros1_backend.hpp) as a seekd adapter and camera, on ROS time.

#include "ros1_backend.hpp"
#include "seekd/core/clock.hpp"
#include "seekd/hw/camera.hpp"
#include "seekd/hw/robot_adapter.hpp"

namespace seekd::ros1 {

class Ros1Robot final : public hw::RobotAdapter, public hw::Camera {
 public:
  explicit Ros1Robot(Options options) : backend_(std::move(options)) {}

  Result<Pose2D> GetPose(hw::Deadline deadline) override;
  Status NavigateTo(const Pose2D& goal, hw::Deadline deadline, std::stop_token stop) override;
  Status Rotate(double angle_rad, hw::Deadline deadline) override;
  Status DriveStraight(double distance_m, hw::Deadline deadline) override;
  Status ApproachSurface(double distance_m, hw::Deadline deadline) override;
  Result<bool> ObstructionAhead(double range_m, hw::Deadline deadline) override;
  Status Stop() override;
  // The head is not driven through ROS yet: a fixed camera.
  Status TiltCamera(double, hw::Deadline) override {
    return Status(StatusCode::kUnimplemented, "this robot's camera does not tilt");
  }
  Result<hw::CameraFrame> Capture(hw::Deadline deadline) override;

 private:
  Backend backend_;
};

class RosClock final : public Clock {
 public:
  double NowS() const override { return RosNowS(); }
};

}  // namespace seekd::ros1
