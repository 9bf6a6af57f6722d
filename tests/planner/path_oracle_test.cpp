#include "seekd/planner/path_oracle.hpp"

#include <gtest/gtest.h>

#include "seekd/maps/viewpoints.hpp"
#include "seekd/planner/field_cache.hpp"

namespace seekd::planner {
namespace {

// The same distances without any pruning: the base class's NearestPerGroup over From().
class UnprunedPathOracle final : public DistanceOracle {
 public:
  explicit UnprunedPathOracle(const maps::Costmap& costmap) : costmap_(costmap) {}
  std::vector<std::optional<double>> From(const Eigen::Vector2d& from,
                                          const std::vector<Eigen::Vector2d>& to) override {
    const maps::DistanceField field(costmap_, from);
    std::vector<std::optional<double>> out;
    for (const auto& p : to) out.push_back(field.To(p));
    return out;
  }

 private:
  const maps::Costmap& costmap_;
};

// A 20 x 20 m room at 0.1 m with walls inside and `n` small tables at random places.
struct RandomHome {
  maps::OccupancyGrid grid;
  std::vector<maps::Polygon> tables;
};

RandomHome MakeHome(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  const int size = 200;
  maps::GridInfo info;
  info.resolution = 0.1;
  info.width = size;
  info.height = size;
  std::vector<std::int8_t> cells(static_cast<size_t>(size) * size, maps::kFree);
  auto block = [&](int c0, int r0, int c1, int r1) {
    for (int r = std::max(0, r0); r < std::min(size, r1); ++r) {
      for (int c = std::max(0, c0); c < std::min(size, c1); ++c)
        cells[static_cast<size_t>(r) * size + c] = maps::kOccupied;
    }
  };
  block(0, 0, size, 1);
  block(0, size - 1, size, size);
  block(0, 0, 1, size);
  block(size - 1, 0, size, size);
  // Two interior walls with doors.
  block(100, 0, 102, 80);
  block(100, 95, 102, 200);
  block(0, 120, 60, 122);
  block(75, 120, 200, 122);
  RandomHome home;
  for (int i = 0; i < n; ++i) {
    const double x = maps::UniformReal(rng, 1.5, 17.5), y = maps::UniformReal(rng, 1.5, 17.5);
    home.tables.push_back({{x, y}, {x + 0.8, y}, {x + 0.8, y + 0.6}, {x, y + 0.6}});
    block(static_cast<int>(x * 10), static_cast<int>(y * 10), static_cast<int>((x + 0.8) * 10),
          static_cast<int>((y + 0.6) * 10));
  }
  home.grid = maps::OccupancyGrid(info, std::move(cells));
  return home;
}

TEST(PathOracleTest, PruningNeverChangesTheGreedyPlan) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const RandomHome home = MakeHome(seed, 12);
    const maps::Costmap costmap(home.grid);
    const Eigen::Vector2d start(1.0, 1.0);
    const auto start_cell = costmap.CellAt(start);
    ASSERT_TRUE(costmap.IsFree(*start_cell));
    const std::int32_t component = costmap.Components()[costmap.Index(*start_cell)];
    std::mt19937_64 rng(seed * 7919);
    std::vector<PlanInput> inputs;
    for (size_t i = 0; i < home.tables.size(); ++i) {
      PlanInput in;
      in.name = "t" + std::to_string(i);
      const PriorCategory cats[] = {PriorCategory::kUnlikely, PriorCategory::kLikely,
                                    PriorCategory::kGuaranteed, PriorCategory::kImpossible};
      in.target_categories = {cats[rng() % 4], cats[rng() % 4]};
      maps::ViewpointOptions options;
      options.candidates = 8;
      in.viewpoints = maps::GenerateViewpoints(home.tables[i], costmap, component, options, rng);
      inputs.push_back(std::move(in));
    }
    for (auto cost : {CostFunction::kNormal, CostFunction::kWeighted, CostFunction::kQuadratic}) {
      GreedyOptions options;
      options.cost = cost;
      PathOracle pruned(costmap);
      UnprunedPathOracle full(costmap);
      EuclideanOracle euclid;
      const Plan a = PlanGreedy(inputs, start, options, pruned, pruned);
      const Plan b = PlanGreedy(inputs, start, options, full, full);
      ASSERT_EQ(a.steps.size(), b.steps.size()) << "seed " << seed;
      for (size_t k = 0; k < a.steps.size(); ++k) {
        EXPECT_EQ(a.steps[k].location, b.steps[k].location) << "seed " << seed << " step " << k;
        EXPECT_EQ(a.steps[k].viewpoint, b.steps[k].viewpoint);
        EXPECT_NEAR(a.steps[k].distance_m, b.steps[k].distance_m, 1e-9);
      }
      EXPECT_EQ(a.omitted.size(), b.omitted.size());
      // Viewpoint by Euclidean distance, cost by path: the mixed mode agrees too.
      PathOracle pruned_mixed(costmap);
      UnprunedPathOracle full_mixed(costmap);
      const Plan c = PlanGreedy(inputs, start, options, pruned_mixed, euclid);
      const Plan d = PlanGreedy(inputs, start, options, full_mixed, euclid);
      ASSERT_EQ(c.steps.size(), d.steps.size());
      for (size_t k = 0; k < c.steps.size(); ++k) {
        EXPECT_EQ(c.steps[k].location, d.steps[k].location) << "mixed, seed " << seed;
        EXPECT_NEAR(c.steps[k].distance_m, d.steps[k].distance_m, 1e-9);
      }
    }
  }
}

TEST(PathOracleTest, PruningSearchesLessThanTheWholeMap) {
  const RandomHome home = MakeHome(3, 12);
  const maps::Costmap costmap(home.grid);
  // Two groups: one 1 m away with bonus 3, one 15 m away with bonus 3. The far one cannot win.
  PathOracle oracle(costmap);
  const std::vector<Eigen::Vector2d> points = {{2.0, 1.0}, {16.0, 1.0}};
  const std::vector<double> bonus = {3.0, 3.0};
  const auto out = oracle.NearestPerGroup({1.0, 1.0}, points, {0, 1}, 2, &bonus);
  ASSERT_TRUE(out[0].point.has_value());
  EXPECT_NEAR(out[0].distance_m, 1.0, 1e-5);
  EXPECT_TRUE(out[1].pruned);
  EXPECT_FALSE(out[1].point.has_value());
  EXPECT_LT(oracle.settled_cells(), costmap.width() * costmap.height() / 10);
}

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
