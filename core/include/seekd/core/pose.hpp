#pragma once
// A robot's pose in a map's frame: what the planner plans from, the search drives to and every
// robot adapter reports. Metres and radians (counter-clockwise positive).

#include <Eigen/Core>

namespace seekd {

struct Pose2D {
  double x = 0;    // m, map frame
  double y = 0;    // m
  double yaw = 0;  // rad
  Eigen::Vector2d xy() const { return {x, y}; }
  bool operator==(const Pose2D&) const = default;
};

}  // namespace seekd
