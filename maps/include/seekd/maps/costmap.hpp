#pragma once
// Where the robot fits: obstacles of the occupancy grid inflated by the robot's radius.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "seekd/maps/occupancy_grid.hpp"

namespace seekd::maps {

struct CostmapOptions {
  double robot_radius_m = 0.25;    // m; cells closer than this to an obstacle are blocked
  bool unknown_is_blocked = true;  // unknown cells count as obstacles
  int occupied_at_least = 50;      // cell values >= this are obstacles (trinary maps use 100)
};

struct Cell {
  int col = 0;
  int row = 0;
  bool operator==(const Cell&) const = default;
};

class Costmap {
 public:
  // Builds the inflated costmap. Inflation compares the distance between cell centres with the
  // radius, using an exact Euclidean distance transform.
  Costmap(const OccupancyGrid& grid, const CostmapOptions& options = {});

  const GridInfo& info() const { return info_; }
  int width() const { return info_.width; }
  int height() const { return info_.height; }
  bool InBounds(const Cell& c) const {
    return c.col >= 0 && c.row >= 0 && c.col < width() && c.row < height();
  }
  // True when the robot's centre may be in this cell. Out-of-bounds cells are not free.
  bool IsFree(const Cell& c) const { return InBounds(c) && free_[Index(c)] != 0; }
  // True when the cell itself is an obstacle (before inflation).
  bool IsObstacle(const Cell& c) const { return InBounds(c) && obstacle_[Index(c)] != 0; }
  // Distance from the cell's centre to the nearest obstacle cell's centre, m.
  double ClearanceM(const Cell& c) const { return clearance_m_[Index(c)]; }

  // The cell holding a map-frame point, or nullopt when the point is off the grid.
  std::optional<Cell> CellAt(const Eigen::Vector2d& p_map) const;
  Eigen::Vector2d Centre(const Cell& c) const { return info_.CellCentre(c.col, c.row); }

  size_t Index(const Cell& c) const { return static_cast<size_t>(c.row) * width() + c.col; }
  Cell CellOf(size_t index) const {
    return {static_cast<int>(index % width()), static_cast<int>(index / width())};
  }

  // Labels of the 8-connected components of free space (0 for blocked cells), so that
  // "reachable from the start" is one comparison.
  const std::vector<std::int32_t>& Components() const { return components_; }

  // The free mask with a blocked one-cell border: (width + 2) x (height + 2), row-major, so
  // that path searches need no bounds checks. Cell (col, row) is at (row + 1) * (width + 2) +
  // col + 1.
  const std::vector<std::uint8_t>& PaddedFree() const { return padded_free_; }

 private:
  // Everything is computed in the constructor: a Costmap is immutable and shared across threads.
  GridInfo info_;
  std::vector<std::uint8_t> free_;
  std::vector<std::uint8_t> obstacle_;
  std::vector<float> clearance_m_;
  std::vector<std::int32_t> components_;
  std::vector<std::uint8_t> padded_free_;
};

}  // namespace seekd::maps
