#pragma once
// What every part of a run reads: the search, what it was asked, the robot, where the robot is
// and how far the search has got. The loop's thread writes it; the pose reporter reads the pose
// only while that thread waits for a drive.

#include <memory>
#include <set>
#include <stop_token>
#include <string>

#include "seekd/core/pose.hpp"
#include "seekd/maps/costmap.hpp"
#include "seekd/search/search_run.hpp"

namespace seekd::search {

struct RunState {
  std::string id;
  StartRequest request;
  SearchRobot robot;
  // A cancel or a shutdown (the thread's stop token), or an event that cannot be stored, stops
  // the robot at once from the thread that asks; `halt` is what the robot and strategies obey.
  std::stop_source halt;
  double t0 = 0;  // robot seconds at the start
  Pose2D pose;    // the last pose believed
  int done = 0, total = 0;
  std::set<std::string> found;
  std::shared_ptr<const maps::Costmap> costmap;  // the world's, once planned

  // The deadline of a robot call expected to take `expected_robot_s` of robot time.
  hw::Deadline DeadlineFor(double expected_robot_s) const {
    return std::chrono::steady_clock::now() +
           std::chrono::milliseconds(static_cast<long>(
               (robot.call_timeout_s + robot.wall_per_robot_s * expected_robot_s) * 1000));
  }
};

}  // namespace seekd::search
