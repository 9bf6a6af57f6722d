// The costmap: obstacles inflated by the robot radius, unknown cells blocked or free.
#include "seekd/maps/costmap.hpp"

#include <gtest/gtest.h>

#include "grids.hpp"
#include "test_support.hpp"

namespace seekd::maps {
namespace {

TEST(CostmapTest, InflatesObstaclesByTheRobotRadius) {
  const OccupancyGrid grid = Grid(21, 21, {{10, 10}});
  CostmapOptions options;
  options.robot_radius_m = 0.25;
  const Costmap costmap(grid, options);
  EXPECT_FALSE(costmap.IsFree({10, 10}));  // the obstacle
  EXPECT_FALSE(costmap.IsFree({12, 10}));  // 0.2 m away
  EXPECT_FALSE(costmap.IsFree({11, 12}));  // sqrt(0.01 + 0.04) = 0.224 m
  EXPECT_TRUE(costmap.IsFree({13, 10}));   // 0.3 m
  EXPECT_TRUE(costmap.IsFree({12, 12}));   // 0.283 m
  EXPECT_NEAR(costmap.ClearanceM({13, 10}), 0.3, 1e-6);
  EXPECT_TRUE(costmap.IsObstacle({10, 10}));
  EXPECT_FALSE(costmap.IsObstacle({12, 10}));
}

TEST(CostmapTest, UnknownCellsAreBlockedByDefault) {
  OccupancyGrid grid = Grid(10, 10);
  std::vector<std::int8_t> cells = grid.cells();
  cells[0] = kUnknown;
  const OccupancyGrid with_unknown(grid.info(), cells);
  CostmapOptions options;
  options.robot_radius_m = 0;
  EXPECT_FALSE(Costmap(with_unknown, options).IsFree({0, 0}));
  options.unknown_is_blocked = false;
  EXPECT_TRUE(Costmap(with_unknown, options).IsFree({0, 0}));
}

}  // namespace
}  // namespace seekd::maps
