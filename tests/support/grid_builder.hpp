#pragma once
// Small occupancy grids drawn in metres, for tests.

#include <memory>

#include "seekd/maps/occupancy_grid.hpp"
#include "seekd/maps/polygon.hpp"

namespace seekd::testing {

class GridBuilder {
 public:
  // A width_m x height_m free room at `res` m per cell with a one-cell wall round it.
  GridBuilder(double width_m, double height_m, double res = 0.05) : res_(res) {
    info_.resolution = res;
    info_.width = static_cast<int>(width_m / res + 0.5);
    info_.height = static_cast<int>(height_m / res + 0.5);
    cells_.assign(static_cast<size_t>(info_.width) * info_.height, maps::kFree);
    Block(0, 0, width_m, res);
    Block(0, height_m - res, width_m, height_m);
    Block(0, 0, res, height_m);
    Block(width_m - res, 0, width_m, height_m);
  }
  // Marks [x0, x1) x [y0, y1) occupied.
  GridBuilder& Block(double x0, double y0, double x1, double y1) {
    for (int r = static_cast<int>(y0 / res_ + 1e-9); r < static_cast<int>(y1 / res_ - 1e-9) + 1;
         ++r) {
      for (int c = static_cast<int>(x0 / res_ + 1e-9); c < static_cast<int>(x1 / res_ - 1e-9) + 1;
           ++c) {
        if (r >= 0 && c >= 0 && r < info_.height && c < info_.width && (c + 0.5) * res_ > x0 &&
            (c + 0.5) * res_ < x1 && (r + 0.5) * res_ > y0 && (r + 0.5) * res_ < y1) {
          cells_[static_cast<size_t>(r) * info_.width + c] = maps::kOccupied;
        }
      }
    }
    return *this;
  }
  // A table: blocked, and returned as a polygon.
  maps::Polygon Table(double x0, double y0, double x1, double y1) {
    Block(x0, y0, x1, y1);
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  }
  std::shared_ptr<const maps::OccupancyGrid> Build() const {
    return std::make_shared<const maps::OccupancyGrid>(info_, cells_);
  }

 private:
  double res_;
  maps::GridInfo info_;
  std::vector<std::int8_t> cells_;
};

}  // namespace seekd::testing
