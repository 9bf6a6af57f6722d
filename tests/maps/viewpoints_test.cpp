// Viewpoints around a location: in the distance band, free and reachable, or none.
#include "seekd/maps/viewpoints.hpp"

#include <gtest/gtest.h>

#include "grids.hpp"
#include "seekd/maps/costmap.hpp"
#include "test_support.hpp"

namespace seekd::maps {
namespace {

TEST(ViewpointsTest, EveryViewpointIsInTheBandFreeAndReachable) {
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

TEST(ViewpointsTest, NoneWhenTheLocationIsWalledOff) {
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
