// The field cache: its distances are the searches' own, each searched once, the least
// recently used dropped past the byte budget.
#include "seekd/planner/field_cache.hpp"

#include <gtest/gtest.h>

#include "random_home.hpp"
#include "seekd/planner/path_oracle.hpp"

namespace seekd::planner {
namespace {

TEST(FieldCacheTest, CachedDistancesAreTheSearchesOwnAndAreSearchedOnce) {
  const RandomHome home = MakeHome(5, 12);
  auto costmap = std::make_shared<const maps::Costmap>(home.grid);
  auto cache = std::make_shared<FieldCache>(costmap, 64u << 20);
  CachedPathOracle cached(cache);
  PathOracle direct(*costmap);
  std::mt19937_64 rng(9);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 40; ++i) {
    points.emplace_back(maps::UniformReal(rng, 0.5, 19.5), maps::UniformReal(rng, 0.5, 19.5));
  }
  for (int round = 0; round < 2; ++round) {
    for (size_t a = 0; a < 10; ++a) {
      const auto want = direct.From(points[a], points);
      const auto got = cached.From(points[a], points);
      ASSERT_EQ(want.size(), got.size());
      for (size_t b = 0; b < points.size(); ++b) {
        EXPECT_EQ(want[b].has_value(), got[b].has_value()) << a << " -> " << b;
        if (want[b] && got[b]) {
          EXPECT_EQ(*want[b], *got[b]) << a << " -> " << b;
        }
      }
    }
  }
  EXPECT_EQ(cache->hits(), 10u);  // the second round searched nothing
}

TEST(FieldCacheTest, TheLeastRecentlyUsedFieldIsDroppedPastTheBudget) {
  const RandomHome home = MakeHome(6, 4);
  auto costmap = std::make_shared<const maps::Costmap>(home.grid);
  auto workspace = std::make_shared<maps::SearchWorkspace>(*costmap);
  const std::size_t one = maps::DistanceTable(maps::DistanceField(*costmap, {3, 3})).bytes();
  FieldCache cache(costmap, 2 * one);
  const Eigen::Vector2d a{3, 3}, b{5, 5}, c{7, 7};
  cache.From(a, workspace);
  cache.From(b, workspace);
  cache.From(a, workspace);  // a is now the most recent
  cache.From(c, workspace);  // drops b
  cache.From(a, workspace);
  EXPECT_EQ(cache.hits(), 2u);
  cache.From(b, workspace);
  EXPECT_EQ(cache.hits(), 2u);
}

}  // namespace
}  // namespace seekd::planner
