#pragma once
// Small grids for the maps tests, built cell by cell.

#include <Eigen/Core>
#include <vector>

#include "seekd/maps/occupancy_grid.hpp"

namespace seekd::maps {

// A w x h grid (0.1 m cells) of free cells; `walls` lists occupied cells.
inline OccupancyGrid Grid(int w, int h, const std::vector<Cell>& walls = {}, double res = 0.1) {
  GridInfo info;
  info.resolution = res;
  info.width = w;
  info.height = h;
  std::vector<std::int8_t> cells(static_cast<size_t>(w) * h, kFree);
  for (const auto& c : walls) cells[static_cast<size_t>(c.row) * w + c.col] = kOccupied;
  return OccupancyGrid(info, std::move(cells));
}

inline Eigen::Vector2d CentreOf(int col, int row, double res = 0.1) {
  return {(col + 0.5) * res, (row + 0.5) * res};
}

}  // namespace seekd::maps
