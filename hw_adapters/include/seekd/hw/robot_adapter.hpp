#pragma once
// The robot as seekd drives it. One implementation per kind of robot (sim, mock, ...), built
// from the server's configuration by type name. Units: metres, radians (counter-clockwise
// positive), seconds.
//
// Every call is blocking and bounded: it returns by its deadline (wall time) or is failed by
// GuardedRobot, and it may be cancelled through the stop token. Failures are Status codes:
// ABORTED (obstructed, lost), DEADLINE_EXCEEDED, CANCELLED, UNAVAILABLE (adapter down),
// FAILED_PRECONDITION (e.g. no path). Implementations must not throw; GuardedRobot turns a
// throw into INTERNAL all the same.

#include <chrono>
#include <memory>
#include <stop_token>
#include <string>
#include <vector>

#include "seekd/core/pose.hpp"
#include "seekd/core/status.hpp"

namespace seekd::hw {

using Deadline = std::chrono::steady_clock::time_point;

// A capability of simulators that real robots lack, asked for through RobotAdapter::placeable.
class Placeable {
 public:
  virtual ~Placeable() = default;
  // Puts the robot at `pose` at once: where it is and where it believes it is.
  [[nodiscard]] virtual Status PlaceAt(const Pose2D& pose, Deadline deadline) = 0;
};

class RobotAdapter {
 public:
  using Ptr = std::shared_ptr<RobotAdapter>;
  virtual ~RobotAdapter() = default;

  // The robot's pose as its localisation believes it.
  [[nodiscard]] virtual Result<Pose2D> GetPose(Deadline deadline) = 0;
  // Drives to `goal` with the navigation stack. FAILED_PRECONDITION when no path exists,
  // ABORTED when the robot cannot get there (blocked, lost), CANCELLED on stop request.
  [[nodiscard]] virtual Status NavigateTo(const Pose2D& goal, Deadline deadline,
                                          std::stop_token stop) = 0;
  // Turns in place by angle_rad (positive: left).
  [[nodiscard]] virtual Status Rotate(double angle_rad, Deadline deadline) = 0;
  // Drives straight ahead by distance_m; ABORTED ("obstructed") if something is in the way.
  [[nodiscard]] virtual Status DriveStraight(double distance_m, Deadline deadline) = 0;
  // Moves forward until the surface ahead is distance_m away; FAILED_PRECONDITION when no
  // surface is in sensor range.
  [[nodiscard]] virtual Status ApproachSurface(double distance_m, Deadline deadline) = 0;
  // True when an obstacle is within range_m ahead (the robot's width taken into account).
  [[nodiscard]] virtual Result<bool> ObstructionAhead(double range_m, Deadline deadline) = 0;
  // Stops any motion now.
  virtual Status Stop() = 0;
  // Tilts the camera to `pitch_rad` below the horizontal (a pan-tilt head), before a look.
  // UNIMPLEMENTED for a fixed camera; INVALID_ARGUMENT outside the head's range. No default: a
  // decorator that forgot to forward it would lose the tilt without a word.
  [[nodiscard]] virtual Status TiltCamera(double pitch_rad, Deadline deadline) = 0;
  // The robot's Placeable side, when it can be put anywhere at once (a simulator, a driver that
  // says PLACE_AT); null for a real robot, which starts a search wherever it is.
  virtual Placeable* placeable() { return nullptr; }
};

}  // namespace seekd::hw
