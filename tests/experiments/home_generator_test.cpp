// Generated homes: deterministic, valid, connected, with truths their priors allow.
#include "seekd/experiments/home_generator.hpp"

#include <gtest/gtest.h>

#include <set>

#include "seekd/maps/costmap.hpp"
#include "seekd/maps/polygon.hpp"
#include "seekd/maps/viewpoints.hpp"

namespace seekd::experiments {
namespace {

TEST(HomeGeneratorTest, SameSeedSameHomeOtherSeedOtherHome) {
  HomeOptions options;
  options.seed = 11;
  auto a = GenerateHome(options, "a");
  auto b = GenerateHome(options, "a");
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->image, b->image);
  EXPECT_EQ(a->locations, b->locations);
  EXPECT_EQ(a->targets, b->targets);
  options.seed = 12;
  auto c = GenerateHome(options, "a");
  ASSERT_TRUE(c.ok());
  EXPECT_NE(a->image, c->image);
}

class HomeGeneratorLayoutTest : public ::testing::TestWithParam<std::string> {};

TEST_P(HomeGeneratorLayoutTest, HomesAreValidAndEveryPieceCanBeReachedFromTheStart) {
  auto layout = HomeLayout(GetParam());
  ASSERT_TRUE(layout.ok());
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    layout->seed = seed;
    auto home = GenerateHome(*layout, "h");
    ASSERT_TRUE(home.ok()) << home.status().ToString();
    ASSERT_FALSE(home->locations.empty());
    // Rooms of 3-5 m with walls: the map is as wide as the rooms in a row.
    const double width_m = home->grid.width() * home->grid.info().resolution;
    EXPECT_GE(width_m, layout->rooms_x * layout->room_min_m);
    EXPECT_LE(width_m, layout->rooms_x * (layout->room_max_m + 0.1) + 0.2);

    const maps::Costmap costmap(home->grid);
    const auto start = costmap.CellAt(home->start.head<2>());
    ASSERT_TRUE(start && costmap.IsFree(*start));
    const auto component = costmap.Components()[costmap.Index(*start)];
    std::set<std::string> names;
    std::mt19937_64 rng(seed);
    for (const auto& l : home->locations) {
      EXPECT_TRUE(names.insert(l.name).second) << l.name;
      EXPECT_TRUE(maps::ValidateLocationSpec(l, &home->grid.info()).ok()) << l.name;
      // The piece is drawn as an obstacle, as furniture is in the reference maps.
      const auto centre = costmap.CellAt(maps::Centroid(l.polygon));
      ASSERT_TRUE(centre);
      EXPECT_TRUE(costmap.IsObstacle(*centre)) << l.name;
      EXPECT_FALSE(maps::GenerateViewpoints(l.polygon, costmap, component, {}, rng).empty())
          << l.name << " cannot be reached";
      EXPECT_EQ(l.priors.size(), static_cast<size_t>(layout->objects));
    }
    ASSERT_EQ(home->truth.size(), static_cast<size_t>(layout->objects));
    for (const auto& t : home->truth) {
      const auto it = std::find_if(home->locations.begin(), home->locations.end(),
                                   [&](const auto& l) { return l.name == t.location; });
      ASSERT_NE(it, home->locations.end());
      EXPECT_NE(it->priors.at(t.object), PriorCategory::kImpossible) << t.object;
      EXPECT_TRUE(maps::ContainsEvenOdd(it->polygon, t.xy)) << t.object;
    }
    EXPECT_GE(home->targets.size(), static_cast<size_t>(layout->targets_min));
    EXPECT_LE(home->targets.size(), static_cast<size_t>(layout->targets_max));
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, HomeGeneratorLayoutTest,
                         ::testing::Values("small", "medium", "large", "hall"));

TEST(HomeGeneratorTest, RefusesOptionsOutOfRange) {
  HomeOptions options;
  options.targets_max = 9;  // more targets than objects
  auto home = GenerateHome(options, "x");
  ASSERT_FALSE(home.ok());
  EXPECT_EQ(home.status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(HomeLayout("castle").ok());
}

}  // namespace
}  // namespace seekd::experiments
