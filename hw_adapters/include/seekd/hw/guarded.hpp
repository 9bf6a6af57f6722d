#pragma once
// Decorators that make any adapter safe to call: each call runs on a worker thread (kept for
// later calls) and is abandoned at its deadline (DEADLINE_EXCEEDED), and an exception becomes
// INTERNAL. A stalled adapter therefore fails the step, never the search or the server.

#include <chrono>

#include "seekd/hw/detector.hpp"
#include "seekd/hw/robot_adapter.hpp"

namespace seekd::hw {

// How a guard calls what it guards. kOnWorker: on a worker, abandoned at its deadline (any
// adapter). kOnCallersThread: on the caller's thread, for an adapter whose every call is
// computation that cannot stall or block (an unpaced simulator), where handing each call to a
// worker and back would cost more than the call; a throw still becomes INTERNAL. Whoever builds
// the adapter knows which it is.
enum class GuardCalls { kOnWorker, kOnCallersThread };

class GuardedRobot final : public RobotAdapter, public Placeable {
 public:
  explicit GuardedRobot(RobotAdapter::Ptr inner, GuardCalls calls = GuardCalls::kOnWorker)
      : inner_(std::move(inner)), calls_(calls) {}
  Result<Pose2D> GetPose(Deadline deadline) override;
  Status NavigateTo(const Pose2D& goal, Deadline deadline, std::stop_token stop) override;
  Status Rotate(double angle_rad, Deadline deadline) override;
  Status DriveStraight(double distance_m, Deadline deadline) override;
  Status ApproachSurface(double distance_m, Deadline deadline) override;
  Result<bool> ObstructionAhead(double range_m, Deadline deadline) override;
  Status Stop() override;
  Status TiltCamera(double pitch_rad, Deadline deadline) override;
  // Placeable when the robot it guards is.
  Placeable* placeable() override { return inner_->placeable() ? this : nullptr; }
  Status PlaceAt(const Pose2D& pose, Deadline deadline) override;

 private:
  RobotAdapter::Ptr inner_;
  GuardCalls calls_;
};

class GuardedDetector final : public Detector {
 public:
  explicit GuardedDetector(Detector::Ptr inner, GuardCalls calls = GuardCalls::kOnWorker)
      : inner_(std::move(inner)), calls_(calls) {}
  Result<std::vector<Detection>> Detect(const std::vector<std::string>& targets, double budget_s,
                                        Deadline deadline) override;

 private:
  Detector::Ptr inner_;
  GuardCalls calls_;
};

}  // namespace seekd::hw
