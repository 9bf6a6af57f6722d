#include "seekd/maps/costmap.hpp"

#include <gtest/gtest.h>

#include "seekd/maps/path_distance.hpp"
#include "seekd/maps/viewpoints.hpp"
#include "test_support.hpp"

namespace seekd::maps {
namespace {

// A w x h grid (0.1 m cells) of free cells; `walls` lists occupied cells.
OccupancyGrid Grid(int w, int h, const std::vector<Cell>& walls = {}, double res = 0.1) {
  GridInfo info;
  info.resolution = res;
  info.width = w;
  info.height = h;
  std::vector<std::int8_t> cells(static_cast<size_t>(w) * h, kFree);
  for (const auto& c : walls) cells[static_cast<size_t>(c.row) * w + c.col] = kOccupied;
  return OccupancyGrid(info, std::move(cells));
}

Eigen::Vector2d CentreOf(int col, int row, double res = 0.1) {
  return {(col + 0.5) * res, (row + 0.5) * res};
}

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

TEST(PathDistanceTest, StraightAndDiagonalLengthsAreOctile) {
  CostmapOptions options;
  options.robot_radius_m = 0;
  const Costmap costmap(Grid(20, 20), options);
  const DistanceField field(costmap, CentreOf(0, 0));
  // 10 cells east: 10 * 0.1 = 1.0 m.
  EXPECT_NEAR(*field.To(CentreOf(10, 0)), 1.0, 1e-5);
  // 5 diagonal cells: 5 * 0.1 * sqrt(2) = 0.7071 m.
  EXPECT_NEAR(*field.To(CentreOf(5, 5)), 0.5 * M_SQRT2, 1e-5);
  // 10 east and 4 north: 4 diagonal + 6 straight = 0.4 * 1.4142 + 0.6 = 1.1657 m.
  EXPECT_NEAR(*field.To(CentreOf(10, 4)), 0.4 * M_SQRT2 + 0.6, 1e-5);
  const auto path = field.PathTo(CentreOf(10, 4));
  ASSERT_EQ(path.size(), 11u);  // 10 steps
  EXPECT_TRUE(path.front().isApprox(CentreOf(0, 0)));
}

TEST(PathDistanceTest, GoesRoundAWallAndReportsUnreachable) {
  // A wall at column 5 from row 0 to row 8 of a 10 x 10 grid: the gap is row 9.
  std::vector<Cell> wall;
  for (int row = 0; row <= 8; ++row) wall.push_back({5, row});
  CostmapOptions options;
  options.robot_radius_m = 0;
  const Costmap costmap(Grid(10, 10, wall), options);
  const DistanceField field(costmap, CentreOf(4, 0));
  // Diagonal steps may not cut a wall's corner, so the path is up column 4 to row 9 (9 cells),
  // east through the gap to (6, 9) (2 cells) and down to row 0 (9 cells): 20 * 0.1 = 2.0 m.
  EXPECT_NEAR(*field.To(CentreOf(6, 0)), 2.0, 1e-5);

  // Close the gap: the far side becomes unreachable, which is nullopt, not a big number.
  wall.push_back({5, 9});
  const Costmap closed(Grid(10, 10, wall), options);
  const DistanceField blocked(closed, CentreOf(4, 0));
  EXPECT_FALSE(blocked.To(CentreOf(6, 0)).has_value());
  EXPECT_TRUE(blocked.PathTo(CentreOf(6, 0)).empty());
  EXPECT_FALSE(blocked.To({-1, -1}).has_value());  // off the map
  // A source in an obstacle reaches nothing.
  EXPECT_FALSE(DistanceField(closed, CentreOf(5, 3)).source_valid());
}

TEST(PathDistanceTest, MatrixIsSymmetricAndMatchesSingleSearches) {
  std::vector<Cell> wall;
  for (int row = 0; row <= 12; ++row) wall.push_back({8, row});
  CostmapOptions options;
  options.robot_radius_m = 0;
  const Costmap costmap(Grid(16, 16, wall), options);
  const std::vector<Eigen::Vector2d> points = {CentreOf(1, 1), CentreOf(14, 2), CentreOf(3, 14),
                                               CentreOf(8, 3) /* in the wall */};
  const DistanceMatrix matrix(costmap, points);
  for (size_t i = 0; i < 3; ++i) {
    const DistanceField field(costmap, points[i]);
    for (size_t j = 0; j < 3; ++j) {
      ASSERT_TRUE(matrix.at(i, j).has_value());
      EXPECT_NEAR(*matrix.at(i, j), *field.To(points[j]), 1e-5);
      EXPECT_DOUBLE_EQ(*matrix.at(i, j), *matrix.at(j, i));
    }
    EXPECT_FALSE(matrix.at(i, 3).has_value());
  }
  EXPECT_FALSE(matrix.at(3, 3).has_value());
}

TEST(ViewpointTest, EveryViewpointIsInTheBandFreeAndReachable) {
  // Walls around a 4 x 4 m room with a table in the middle.
  std::vector<Cell> walls;
  for (int i = 0; i < 40; ++i) {
    walls.push_back({i, 0});
    walls.push_back({i, 39});
    walls.push_back({0, i});
    walls.push_back({39, i});
  }
  for (int c = 16; c < 24; ++c) {
    for (int r = 18; r < 22; ++r) walls.push_back({c, r});
  }
  const Costmap costmap(Grid(40, 40, walls));
  const Polygon table = {{1.6, 1.8}, {2.4, 1.8}, {2.4, 2.2}, {1.6, 2.2}};
  const auto start = costmap.CellAt({0.5, 0.5});
  ASSERT_TRUE(start && costmap.IsFree(*start));
  const std::int32_t component = costmap.Components()[costmap.Index(*start)];
  ViewpointOptions options;
  std::mt19937_64 rng(7);
  const auto points = GenerateViewpoints(table, costmap, component, options, rng);
  ASSERT_EQ(static_cast<int>(points.size()), options.candidates);
  for (const auto& p : points) {
    const double d = PointPolygonDistance(table, p);
    EXPECT_GE(d, options.thresh_min_m);
    EXPECT_LE(d, options.thresh_max_m);
    EXPECT_FALSE(ContainsEvenOdd(table, p));
    EXPECT_TRUE(costmap.IsFree(*costmap.CellAt(p)));
    EXPECT_EQ(costmap.Components()[costmap.Index(*costmap.CellAt(p))], component);
  }
  std::mt19937_64 same(7), other(8);
  EXPECT_EQ(GenerateViewpoints(table, costmap, component, options, same), points);
  EXPECT_NE(GenerateViewpoints(table, costmap, component, options, other), points);
}

TEST(ViewpointTest, NoneWhenTheLocationIsWalledOff) {
  // The table sits in a closed box; the start is outside it.
  std::vector<Cell> walls;
  for (int i = 10; i <= 30; ++i) {
    walls.push_back({i, 10});
    walls.push_back({i, 30});
    walls.push_back({10, i});
    walls.push_back({30, i});
  }
  const Costmap costmap(Grid(40, 40, walls));
  const auto start = costmap.CellAt({0.3, 0.3});
  const std::int32_t component = costmap.Components()[costmap.Index(*start)];
  const Polygon table = {{1.8, 1.8}, {2.2, 1.8}, {2.2, 2.2}, {1.8, 2.2}};
  std::mt19937_64 rng(1);
  EXPECT_TRUE(GenerateViewpoints(table, costmap, component, {}, rng).empty());
}

}  // namespace
}  // namespace seekd::maps
