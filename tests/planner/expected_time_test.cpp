// The expected-time planner against brute force and Smith's rule, and its time-budget mode.
#include "seekd/planner/expected_time.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "seekd/planner/belief.hpp"
#include "seekd/planner/strategy.hpp"

namespace seekd::planner {
namespace {

// n locations at random points in a 10 m square, the start at the origin; speed 0.5 m/s.
TimeInstance RandomInstance(size_t n, std::mt19937_64& rng, bool zero_travel = false) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector2d> at = {{0, 0}};
  TimeInstance in;
  for (size_t i = 0; i < n; ++i) {
    at.emplace_back(10 * u(rng), 10 * u(rng));
    in.probability.push_back(u(rng) < 0.2 ? 0.0 : u(rng));
    in.search_s.push_back(5 + 40 * u(rng));
  }
  in.travel_s.resize((n + 1) * (n + 1));
  for (size_t a = 0; a <= n; ++a)
    for (size_t b = 0; b <= n; ++b)
      in.travel_s[a * (n + 1) + b] = zero_travel ? 0.0 : (at[a] - at[b]).norm() / 0.5;
  return in;
}

double BruteForce(const TimeInstance& in, std::vector<size_t>* best_order) {
  std::vector<size_t> order;
  for (size_t i = 0; i < in.size(); ++i)
    if (in.probability[i] > 0) order.push_back(i);
  double best = std::numeric_limits<double>::infinity();
  do {
    const double v = ExpectedTimeObjective(in, order);
    if (v < best) {
      best = v;
      if (best_order) *best_order = order;
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

TEST(ExpectedTimeTest, ObjectiveIsTheSumOfProbabilityTimesCompletion) {
  TimeInstance in;
  in.probability = {0.5, 0.25};
  in.search_s = {10, 20};
  // start -> 0: 4 s, start -> 1: 6 s, 0 <-> 1: 3 s.
  in.travel_s = {0, 4, 6, 4, 0, 3, 6, 3, 0};
  std::vector<double> completion;
  // Order 0, 1: C_0 = 4 + 10 = 14, C_1 = 14 + 3 + 20 = 37: 0.5 * 14 + 0.25 * 37 = 16.25.
  EXPECT_DOUBLE_EQ(ExpectedTimeObjective(in, {0, 1}, &completion), 16.25);
  EXPECT_EQ(completion, (std::vector<double>{14, 37}));
  // Order 1, 0: C_1 = 26, C_0 = 39: 0.25 * 26 + 0.5 * 39 = 26.
  EXPECT_DOUBLE_EQ(ExpectedTimeObjective(in, {1, 0}), 26);
  auto exact = ExactExpectedTimeOrder(in);
  ASSERT_TRUE(exact.ok());
  EXPECT_EQ(exact->order, (std::vector<size_t>{0, 1}));
  EXPECT_DOUBLE_EQ(exact->objective, 16.25);
  EXPECT_TRUE(exact->optimal);
}

TEST(ExpectedTimeTest, DynamicProgrammeEqualsBruteForceUpToSevenLocations) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const size_t n = 1 + trial % 7;
    const TimeInstance in = RandomInstance(n, rng);
    const double brute = BruteForce(in, nullptr);
    auto exact = ExactExpectedTimeOrder(in);
    ASSERT_TRUE(exact.ok());
    EXPECT_NEAR(exact->objective, brute, 1e-9 * std::max(1.0, brute)) << "trial " << trial;
    // Every location with some probability is in the order, and no other.
    const size_t positive =
        std::count_if(in.probability.begin(), in.probability.end(), [](double p) { return p > 0; });
    EXPECT_EQ(exact->order.size(), positive);
  }
}

TEST(ExpectedTimeTest, WithoutTravelTheOptimumFollowsSmithsRule) {
  // Zero travel: the order by probability over search time, highest first, is optimal
  // (Smith, 1956). The programme must reach its value and respect the ratio order.
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const size_t n = 2 + trial % 11;
    const TimeInstance in = RandomInstance(n, rng, /*zero_travel=*/true);
    std::vector<size_t> smith;
    for (size_t i = 0; i < n; ++i)
      if (in.probability[i] > 0) smith.push_back(i);
    std::sort(smith.begin(), smith.end(), [&](size_t a, size_t b) {
      return in.probability[a] / in.search_s[a] > in.probability[b] / in.search_s[b];
    });
    auto exact = ExactExpectedTimeOrder(in);
    ASSERT_TRUE(exact.ok());
    EXPECT_NEAR(exact->objective, ExpectedTimeObjective(in, smith), 1e-9);
    for (size_t k = 1; k < exact->order.size(); ++k) {
      const size_t a = exact->order[k - 1], b = exact->order[k];
      EXPECT_GE(in.probability[a] / in.search_s[a], in.probability[b] / in.search_s[b] - 1e-12);
    }
    // The heuristic starts from the same rule, so it is optimal here too.
    EXPECT_NEAR(HeuristicExpectedTimeOrder(in).objective, exact->objective, 1e-9);
  }
}

TEST(ExpectedTimeTest, HeuristicIsNeverBetterThanTheOptimumAndCoversEveryLocation) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const TimeInstance in = RandomInstance(4 + trial % 10, rng);
    auto exact = ExactExpectedTimeOrder(in);
    ASSERT_TRUE(exact.ok());
    const TimedOrder h = HeuristicExpectedTimeOrder(in);
    EXPECT_GE(h.objective, exact->objective - 1e-9);
    EXPECT_EQ(h.order.size(), exact->order.size());
    std::vector<size_t> sorted = h.order;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_TRUE(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
  }
}

TEST(ExpectedTimeTest, ExactPlannerRefusesMoreLocationsThanItsLimit) {
  std::mt19937_64 rng(1);
  TimeInstance in = RandomInstance(12, rng);
  std::fill(in.probability.begin(), in.probability.end(), 0.1);
  auto r = ExactExpectedTimeOrder(in, 10);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
}

TEST(ExpectedTimeTest, TimeBudgetModeFindsTheMostProbabilityWithinTheBudget) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const size_t n = 1 + trial % 6;
    const TimeInstance in = RandomInstance(n, rng);
    const double budget = 20 + 5.0 * (trial % 20);
    // Brute force: every order, the probability whose search ends within the budget.
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    double best = 0;
    do {
      std::vector<double> c;
      ExpectedTimeObjective(in, order, &c);
      double mass = 0;
      for (size_t k = 0; k < n && c[k] <= budget; ++k) mass += in.probability[order[k]];
      best = std::max(best, mass);
    } while (std::next_permutation(order.begin(), order.end()));
    double within = -1;
    const TimedOrder t = TimeBudgetOrder(in, budget, 16, {}, &within);
    EXPECT_NEAR(within, best, 1e-9) << "trial " << trial;
    // The order's own prefix within the budget holds that probability.
    std::vector<double> c;
    ExpectedTimeObjective(in, t.order, &c);
    double mass = 0;
    for (size_t k = 0; k < t.order.size() && c[k] <= budget; ++k)
      mass += in.probability[t.order[k]];
    EXPECT_GE(mass, within - 1e-9);
  }
}

TEST(ExpectedTimePlanTest, PlansOnViewpointsAndReportsPerTarget) {
  // Three locations in a line; the far one is the most likely for target 0, target 1 is only
  // at the near one; one location has no viewpoint, one is impossible.
  std::vector<ExpectedTimeInput> inputs = {
      {"a", "near", {0.2, 1.0}, {{1, 0}, {1.5, 0}}, 10},
      {"b", "far", {0.8, 0.0}, {{10, 0}}, 10},
      {"c", "none", {0.0, 0.0}, {{5, 0}}, 10},
      {"d", "blind", {0.5, 0.0}, {}, 10},
  };
  EuclideanOracle oracle;
  ExpectedTimeOptions options;
  options.speed_mps = 1;
  const ExpectedTimePlan plan = PlanExpectedTime(inputs, {0, 0}, options, oracle);
  ASSERT_EQ(plan.plan.steps.size(), 2u);
  EXPECT_EQ(plan.plan.steps[0].location, 0u);
  EXPECT_EQ(plan.plan.steps[0].viewpoint, Eigen::Vector2d(1, 0));  // nearest to the start
  EXPECT_EQ(plan.plan.steps[1].location, 1u);
  // C_near = 1 + 10 = 11, C_far = 11 + 9 + 10 = 30.
  EXPECT_DOUBLE_EQ(plan.plan.steps[0].cost, 11);
  EXPECT_DOUBLE_EQ(plan.plan.steps[1].cost, 30);
  EXPECT_DOUBLE_EQ(plan.expected_s, 1.2 * 11 + 0.8 * 30);
  ASSERT_EQ(plan.target_expected_s.size(), 2u);
  EXPECT_DOUBLE_EQ(plan.target_expected_s[0], 0.2 * 11 + 0.8 * 30);
  EXPECT_DOUBLE_EQ(plan.target_expected_s[1], 11);
  EXPECT_DOUBLE_EQ(plan.target_found[0], 1.0);
  EXPECT_TRUE(plan.optimal);
  ASSERT_EQ(plan.plan.omitted.size(), 2u);
  EXPECT_EQ(plan.plan.omitted[0].reason, OmitReason::kAllImpossible);
  EXPECT_EQ(plan.plan.omitted[1].reason, OmitReason::kNoViewpoint);
  // With a 15 s budget only the near location fits: P = 1.2 within it.
  options.mode = ExpectedTimeMode::kTimeBudget;
  options.time_budget_s = 15;
  const ExpectedTimePlan budgeted = PlanExpectedTime(inputs, {0, 0}, options, oracle);
  EXPECT_DOUBLE_EQ(budgeted.within_budget, 1.2);
  options.time_budget_s = 30;  // both: the far one's search ends at 30 s
  EXPECT_DOUBLE_EQ(PlanExpectedTime(inputs, {0, 0}, options, oracle).within_budget, 2.0);
  options.time_budget_s = 5;  // neither
  EXPECT_DOUBLE_EQ(PlanExpectedTime(inputs, {0, 0}, options, oracle).within_budget, 0.0);
}

// A 1.2 x 0.8 m unit: step-by-step's loop is 4.0 + 2 pi 0.3 = 5.885 m, so 6 stops of one look
// each (6 s, two 90-degree turns at 0.8 rad/s) and the loop at 0.3 m/s. With three levels each
// stop looks three times; with look_at_levels off, once.
TEST(ExpectedTimeSearchSecondsTest, EachLevelAddsALookAtEveryStop) {
  const maps::Polygon unit = {{0, 0}, {1.2, 0}, {1.2, 0.8}, {0, 0.8}};
  StrategyOptions options;
  const double loop = 4.0 + 2 * M_PI * 0.3;
  const double one = EstimateSearchSeconds(Strategy::kStepByStep, options, unit, 0.3);
  EXPECT_NEAR(one, 6 * (6.0 + M_PI / 0.8) + loop / 0.3, 1e-9);
  EXPECT_NEAR(EstimateSearchSeconds(Strategy::kStepByStep, options, unit, 0.3, 0.8, 3),
              one + 6 * 2 * 6.0, 1e-9);
  options.look_at_levels = false;
  EXPECT_DOUBLE_EQ(EstimateSearchSeconds(Strategy::kStepByStep, options, unit, 0.3, 0.8, 3), one);
}

}  // namespace
}  // namespace seekd::planner
