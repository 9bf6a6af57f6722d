#include "seekd/planner/path_oracle.hpp"

#include <gtest/gtest.h>

#include "random_home.hpp"
#include "seekd/maps/viewpoints.hpp"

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

}  // namespace
}  // namespace seekd::planner
