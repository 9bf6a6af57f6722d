#include "seekd/planner/greedy.hpp"

#include <gtest/gtest.h>

namespace seekd::planner {
namespace {

using C = PriorCategory;

// Three locations, two targets, the robot at the origin, one viewpoint each:
//   X at (0, 2.5), priors (likely, likely):        normal 4, weighted 2.4, quadratic 2
//   Y at (-2.6, 0), priors (guaranteed, impossible): normal 3, weighted 1.8, quadratic 2.25
//   Z at (1, 0), priors (unlikely, unlikely):       normal 2, weighted 1.2, quadratic 0.5
// First step (d: X 2.5, Y 2.6, Z 1):
//   normal:    X 1.5,  Y 0.4,   Z 1.0   -> X
//   weighted:  X -0.1, Y -0.8,  Z 0.2   -> Z
//   quadratic: X -0.5, Y -0.35, Z -0.5  -> Y
// Then, with |XY| = sqrt(2.6^2 + 2.5^2) = 3.607, |XZ| = sqrt(1 + 6.25) = 2.693, |YZ| = 3.6:
//   normal from X:    Y 3 - 3.607 = -0.607, Z 2 - 2.693 = -0.693        -> Y, then Z
//   weighted from Z:  X 2.4 - 2.693 = -0.293, Y 1.8 - 3.6 = -1.8        -> X, then Y
//   quadratic from Y: X 2 - 3.607 = -1.607, Z 0.5 - 3.6 = -3.1          -> X, then Z
std::vector<PlanInput> ThreeLocations() {
  return {
      {"x", "X", {C::kLikely, C::kLikely}, {{0, 2.5}}},
      {"y", "Y", {C::kGuaranteed, C::kImpossible}, {{-2.6, 0}}},
      {"z", "Z", {C::kUnlikely, C::kUnlikely}, {{1, 0}}},
  };
}

std::vector<std::string> Order(const Plan& plan, const std::vector<PlanInput>& inputs) {
  std::vector<std::string> names;
  for (const auto& s : plan.steps) names.push_back(inputs[s.location].name);
  return names;
}

TEST(GreedyTest, TheThreeCostFunctionsGiveThreeOrders) {
  const auto inputs = ThreeLocations();
  EuclideanOracle euclid;
  GreedyOptions options;
  options.cost = CostFunction::kNormal;
  const Plan normal = PlanGreedy(inputs, {0, 0}, options, euclid, euclid);
  options.cost = CostFunction::kWeighted;
  const Plan weighted = PlanGreedy(inputs, {0, 0}, options, euclid, euclid);
  options.cost = CostFunction::kQuadratic;
  const Plan quadratic = PlanGreedy(inputs, {0, 0}, options, euclid, euclid);
  EXPECT_EQ(Order(normal, inputs), (std::vector<std::string>{"X", "Y", "Z"}));
  EXPECT_EQ(Order(weighted, inputs), (std::vector<std::string>{"Z", "X", "Y"}));
  EXPECT_EQ(Order(quadratic, inputs), (std::vector<std::string>{"Y", "X", "Z"}));

  EXPECT_NEAR(normal.steps[0].cost, 1.5, 1e-12);
  EXPECT_NEAR(weighted.steps[0].cost, 0.2, 1e-12);
  EXPECT_NEAR(quadratic.steps[0].cost, -0.35, 1e-12);
  EXPECT_NEAR(normal.steps[1].cost, 3 - std::hypot(2.6, 2.5), 1e-12);
}

TEST(GreedyTest, TotalsAndTravelTimes) {
  const auto inputs = ThreeLocations();
  EuclideanOracle euclid;
  GreedyOptions options;
  options.speed_mps = 0.5;
  const Plan plan = PlanGreedy(inputs, {0, 0}, options, euclid, euclid);
  // X, Y, Z: 2.5 + 3.607 + 3.6.
  const double expected = 2.5 + std::hypot(2.6, 2.5) + 3.6;
  EXPECT_NEAR(plan.total_distance_m, expected, 1e-12);
  EXPECT_NEAR(plan.total_time_s, expected / 0.5, 1e-12);
  EXPECT_NEAR(plan.steps[0].travel_time_s, 5.0, 1e-12);
  ASSERT_EQ(plan.steps[0].route.size(), 2u);
  EXPECT_EQ(plan.steps[1].route.front(), Eigen::Vector2d(0, 2.5));
}

TEST(GreedyTest, PicksTheViewpointNearestTheRobot) {
  // One location with two viewpoints; the second is nearer the start.
  const std::vector<PlanInput> inputs = {{"a", "A", {C::kLikely}, {{5, 0}, {0, 3}}}};
  EuclideanOracle euclid;
  const Plan plan = PlanGreedy(inputs, {0, 0}, {}, euclid, euclid);
  ASSERT_EQ(plan.steps.size(), 1u);
  EXPECT_EQ(plan.steps[0].viewpoint, Eigen::Vector2d(0, 3));
  EXPECT_DOUBLE_EQ(plan.steps[0].distance_m, 3.0);
}

TEST(GreedyTest, LeavesOutImpossibleAndViewpointlessLocations) {
  const std::vector<PlanInput> inputs = {
      {"a", "A", {C::kImpossible, C::kImpossible}, {{1, 0}}},
      {"b", "B", {C::kLikely, C::kImpossible}, {}},
      {"c", "C", {C::kUnlikely, C::kImpossible}, {{2, 0}}},
  };
  EuclideanOracle euclid;
  const Plan plan = PlanGreedy(inputs, {0, 0}, {}, euclid, euclid);
  ASSERT_EQ(plan.steps.size(), 1u);
  EXPECT_EQ(plan.steps[0].location, 2u);
  ASSERT_EQ(plan.omitted.size(), 2u);
  EXPECT_EQ(plan.omitted[0].reason, OmitReason::kAllImpossible);
  EXPECT_EQ(plan.omitted[1].reason, OmitReason::kNoViewpoint);
}

// An oracle under which nothing can be reached.
class NothingReachable final : public DistanceOracle {
 public:
  std::vector<std::optional<double>> From(const Eigen::Vector2d&,
                                          const std::vector<Eigen::Vector2d>& to) override {
    return std::vector<std::optional<double>>(to.size());
  }
};

TEST(GreedyTest, ReportsUnreachableLocations) {
  const auto inputs = ThreeLocations();
  NothingReachable none;
  const Plan plan = PlanGreedy(inputs, {0, 0}, {}, none, none);
  EXPECT_TRUE(plan.steps.empty());
  ASSERT_EQ(plan.omitted.size(), 3u);
  for (const auto& o : plan.omitted) EXPECT_EQ(o.reason, OmitReason::kUnreachable);
}

// "Earlier" is the order of the inputs, not of ids or names: the ids here run against the
// alphabet, so a plan that broke ties alphabetically would start at the second input.
TEST(GreedyTest, TiesGoToTheEarlierLocation) {
  EuclideanOracle euclid;
  for (const auto& [first, second] : {std::pair{"z", "a"}, std::pair{"a", "z"}}) {
    const std::vector<PlanInput> inputs = {
        {first, first, {C::kLikely}, {{0, 1}}},
        {second, second, {C::kLikely}, {{1, 0}}},
    };
    const Plan plan = PlanGreedy(inputs, {0, 0}, {}, euclid, euclid);
    ASSERT_EQ(plan.steps.size(), 2u) << first;
    EXPECT_EQ(plan.steps[0].location, 0u) << "inputs " << first << ", " << second;
    EXPECT_EQ(plan.steps[1].location, 1u) << "inputs " << first << ", " << second;
  }
}

}  // namespace
}  // namespace seekd::planner
