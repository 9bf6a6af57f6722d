#pragma once
// A drive to a location's viewpoint, as a navigation stack's behaviours make it (move_base's
// recovery behaviours, Nav2's behaviour server): the drive, and when it fails a wait for a lost
// driver, then the recoveries (re-localise, turn in place, back up, another viewpoint), each
// announced; the robot is taken to be stuck after too many failures in a row. It also keeps
// the run's pose: a pose off the map is not believed.

#include <optional>
#include <string>
#include <vector>

#include "pose_reporter.hpp"
#include "recorder.hpp"
#include "run_state.hpp"

namespace seekd::search {

class Navigator {
 public:
  Navigator(RunState& run, Recorder& recorder)
      : run_(run), recorder_(recorder), reporter_(run, recorder) {}

  // Drives to `goal` (expected `distance_m` away); when that fails, tries the recoveries before
  // giving up on it. `goal` becomes the viewpoint that was reached; `alternatives` are the
  // location's other viewpoint candidates.
  Status Navigate(const storage::LocationRecord& location, Pose2D& goal, double distance_m,
                  const std::vector<Eigen::Vector2d>& alternatives);
  // The recoveries after `failure`, each followed by another try at `goal`.
  Status Recover(const storage::LocationRecord& location, Pose2D& goal,
                 const std::vector<Eigen::Vector2d>& alternatives, const Status& failure);
  // Asks the robot where it is; a pose off the map is not believed, and said once.
  void RefreshPose();

  // Set when the robot is taken to be stuck (why); empty while it is not.
  const std::string& stuck() const { return stuck_; }
  // Robot time lost to recoveries: their actions and the navigations after them that failed.
  double recovery_s() const { return recovery_s_; }

 private:
  Status AwaitDriver(const storage::LocationRecord& location, const Pose2D& goal,
                     const Status& failure);
  hw::Deadline NavigationDeadline(const Pose2D& goal) const;
  // The robot's NavigateTo, with the pose reported while it drives.
  Status DriveTo(const storage::LocationRecord& location, const Pose2D& goal,
                 hw::Deadline deadline);
  std::optional<Pose2D> OtherViewpoint(const storage::LocationRecord& location, const Pose2D& goal,
                                       const std::vector<Eigen::Vector2d>& alternatives) const;

  RunState& run_;
  Recorder& recorder_;
  int failed_in_a_row_ = 0;  // navigations that failed, recoveries included
  double recovery_s_ = 0;
  std::string stuck_;
  bool off_map_reported_ = false;
  PoseReporter reporter_;  // last: its thread is joined before the rest goes
};

}  // namespace seekd::search
