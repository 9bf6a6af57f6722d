#pragma once
// The narrow passages of a home: doorways and corridors where two robots cannot pass each
// other, so that robots sharing a home take turns through them.

#include <Eigen/Core>
#include <cstdint>
#include <set>
#include <vector>

#include "seekd/maps/costmap.hpp"

namespace seekd::maps {

// A free cell of the costmap is narrow when no disc of twice the robot radius fits in the free
// space within one radius of it: there, two robots of that radius cannot be side by side
// (a corridor or doorway narrower than about four radii). A passage is a group of narrow cells
// (8-connected) that opens onto wide space in two places or more: a doorway, a corridor between
// rooms. A room's corner, or a dead end, opens in one place and is none. Numbered from 1.
class Passages {
 public:
  Passages(const Costmap& costmap, double robot_radius_m);

  int count() const { return count_; }
  // The passage a cell belongs to; 0 for a wide or blocked cell (or one off the map).
  std::int32_t At(const Cell& c) const;
  // The passages a route crosses: its points (map frame) and the segments between them.
  std::set<std::int32_t> Along(const std::vector<Eigen::Vector2d>& route) const;

 private:
  void KeepThoroughfares(std::vector<std::int32_t>& narrow, int groups);

  const Costmap& costmap_;
  std::vector<std::int32_t> labels_;
  int count_ = 0;
};

}  // namespace seekd::maps
