// Narrow passages: a doorway or corridor where two robots cannot pass each other is one, a wide
// opening is none, and a route says which it crosses.
#include "seekd/maps/passages.hpp"

#include <gtest/gtest.h>

#include "grid_builder.hpp"

namespace seekd::maps {
namespace {

using seekd::testing::GridBuilder;

constexpr double kRadius = 0.25;

// Two 3 m rooms side by side, the wall between them (x in [3, 3.1]) open for y in [2 - w/2,
// 2 + w/2].
std::shared_ptr<const OccupancyGrid> TwoRooms(double door_m) {
  GridBuilder grid(6.1, 4);
  grid.Block(3, 0, 3.1, 2 - door_m / 2).Block(3, 2 + door_m / 2, 3.1, 4);
  return grid.Build();
}

std::int32_t PassageAt(const Passages& passages, const Costmap& costmap, Eigen::Vector2d p) {
  return passages.At(*costmap.CellAt(p));
}

TEST(PassagesTest, ADoorwayNarrowerThanFourRadiiIsOnePassage) {
  const Costmap costmap(*TwoRooms(0.8), {kRadius});
  const Passages passages(costmap, kRadius);
  EXPECT_EQ(passages.count(), 1);
  EXPECT_EQ(PassageAt(passages, costmap, {3.05, 2.0}), 1) << "the doorway";
  EXPECT_EQ(PassageAt(passages, costmap, {1.5, 2.0}), 0) << "the room";
  EXPECT_EQ(PassageAt(passages, costmap, {2.6, 3.0}), 0) << "along the wall, away from the door";
  EXPECT_EQ(passages.Along({{1.0, 2.0}, {5.0, 2.0}}), (std::set<std::int32_t>{1}))
      << "a straight route through the door, its segment sampled";
  EXPECT_TRUE(passages.Along({{1.0, 1.0}, {2.0, 3.0}}).empty()) << "a route within one room";
}

TEST(PassagesTest, AnOpeningTwoRobotsPassInIsNone) {
  const Costmap costmap(*TwoRooms(1.4), {kRadius});
  EXPECT_EQ(Passages(costmap, kRadius).count(), 0);
  const Costmap open(*GridBuilder(5, 5).Build(), {kRadius});
  EXPECT_EQ(Passages(open, kRadius).count(), 0) << "an empty room, its walls hugged or not";
}

TEST(PassagesTest, EachNarrowCorridorIsAPassageOfItsOwn) {
  // Two corridors 0.8 m wide, from a hall at the west to one at the east.
  GridBuilder grid(8, 5);
  grid.Block(2, 0, 6, 1).Block(2, 1.8, 6, 3.2).Block(2, 4, 6, 5);
  const Costmap costmap(*grid.Build(), {kRadius});
  const Passages passages(costmap, kRadius);
  ASSERT_EQ(passages.count(), 2);
  const auto south = PassageAt(passages, costmap, {4, 1.4});
  const auto north = PassageAt(passages, costmap, {4, 3.6});
  EXPECT_NE(south, 0);
  EXPECT_NE(north, 0);
  EXPECT_NE(south, north);
  EXPECT_EQ(PassageAt(passages, costmap, {2.5, 1.4}), south) << "the whole corridor is one";
  EXPECT_EQ(passages.Along({{1, 1.4}, {7, 1.4}}), (std::set<std::int32_t>{south}));
}

}  // namespace
}  // namespace seekd::maps
