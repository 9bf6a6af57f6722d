#pragma once
// Scripted adapters for service tests: each call takes the next scripted outcome for its kind
// (OK when none is left) and is logged, so tests can assert the sequence of robot actions.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "seekd/hw/detector.hpp"
#include "seekd/hw/robot_adapter.hpp"

namespace seekd::hw {

struct ScriptedOutcome {
  Status status;       // what the call returns
  double stall_s = 0;  // wall seconds to block before returning (to test deadlines); a Stop()
                       // ends the stall, and the call then returns CANCELLED, as a robot would
};

class MockRobot final : public RobotAdapter {
 public:
  explicit MockRobot(Pose2D start = {}) : pose_(start) {}

  // Kinds: "navigate", "rotate", "drive", "approach", "obstruction" (status OK = clear,
  // ABORTED = obstructed), "pose", "tilt".
  void Script(const std::string& kind, std::vector<ScriptedOutcome> outcomes);
  // The calls made, e.g. "navigate 1.00 2.00", "rotate -1.571", "drive 1.00", "approach 0.30".
  std::vector<std::string> calls() const;

  Result<Pose2D> GetPose(Deadline deadline) override;
  Status NavigateTo(const Pose2D& goal, Deadline deadline, std::stop_token stop) override;
  Status Rotate(double angle_rad, Deadline deadline) override;
  Status DriveStraight(double distance_m, Deadline deadline) override;
  Status ApproachSurface(double distance_m, Deadline deadline) override;
  Result<bool> ObstructionAhead(double range_m, Deadline deadline) override;
  Status Stop() override;
  Status TiltCamera(double pitch_rad, Deadline deadline) override;

 private:
  ScriptedOutcome Next(const std::string& kind, std::string call);
  mutable std::mutex mutex_;
  std::condition_variable stopped_;
  std::uint64_t stops_ = 0;
  Pose2D pose_;
  std::map<std::string, std::deque<ScriptedOutcome>> script_;
  std::vector<std::string> calls_;
};

class MockDetector final : public Detector {
 public:
  // Each Detect call returns the next scripted list (empty when none is left).
  void Script(std::vector<std::vector<Detection>> looks);
  // Or: detect `object` on every look made within `radius_m` of `where`, using `robot` for the
  // pose.
  void PlaceObject(std::shared_ptr<MockRobot> robot, std::string object, Eigen::Vector2d where,
                   double radius_m);
  int looks() const;

  Result<std::vector<Detection>> Detect(const std::vector<std::string>& targets, double budget_s,
                                        Deadline deadline) override;

 private:
  struct Placed {
    std::string object;
    Eigen::Vector2d where;
    double radius_m;
  };
  mutable std::mutex mutex_;
  std::deque<std::vector<Detection>> script_;
  std::shared_ptr<MockRobot> robot_;
  std::vector<Placed> placed_;
  int looks_ = 0;
};

}  // namespace seekd::hw
