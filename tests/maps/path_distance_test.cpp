// Path distances on the costmap: octile lengths, walls gone round, the distance matrix.
#include "seekd/maps/path_distance.hpp"

#include <gtest/gtest.h>

#include "grids.hpp"
#include "seekd/maps/costmap.hpp"
#include "test_support.hpp"

namespace seekd::maps {
namespace {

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

}  // namespace
}  // namespace seekd::maps
