// Several robots, one search: the team planner against brute force, and what its splits mean.
#include "seekd/planner/team.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "random_team.hpp"

namespace seekd::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Every split and every order: each assignment of the locations to robots, each robot's share
// in each of its orders.
double BruteForce(const TeamInstance& in) {
  std::vector<size_t> loc;
  for (size_t i = 0; i < in.size(); ++i)
    if (in.probability[i] > 0) loc.push_back(i);
  const size_t robots = in.robots.size();
  std::vector<size_t> owner(loc.size(), 0);
  double best = kInf;
  for (;;) {
    double total = 0;
    for (size_t r = 0; r < robots; ++r) {
      std::vector<size_t> share;
      for (size_t k = 0; k < loc.size(); ++k)
        if (owner[k] == r) share.push_back(loc[k]);
      double least = kInf;
      do {
        least = std::min(least, ExpectedTimeObjective(in.ForRobot(r), share));
      } while (std::next_permutation(share.begin(), share.end()));
      total += least;
    }
    best = std::min(best, total);
    size_t k = 0;
    while (k < owner.size() && ++owner[k] == robots) owner[k++] = 0;
    if (k == owner.size()) break;
  }
  return best;
}

TEST(TeamTest, TheExactSplitEqualsBruteForceUpToSevenLocationsAndThreeRobots) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const size_t n = 3 + trial % 5, robots = 1 + trial % 3;
    const TeamInstance in = RandomTeam(n, robots, rng);
    auto exact = ExactTeamPlan(in);
    ASSERT_TRUE(exact.ok()) << exact.status().message();
    const double brute = BruteForce(in);
    EXPECT_NEAR(exact->objective, brute, 1e-9 * brute) << "trial " << trial;
    EXPECT_TRUE(exact->optimal);
    size_t planned = 0;
    for (const auto& order : exact->orders) planned += order.size();
    EXPECT_EQ(planned,
              static_cast<size_t>(std::count_if(in.probability.begin(), in.probability.end(),
                                                [](double p) { return p > 0; })));
  }
}

TEST(TeamTest, TheHeuristicIsNeverBelowTheOptimumAndCloseToIt) {
  std::mt19937_64 rng(12);
  double worst = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const TeamInstance in = RandomTeam(8, 2 + trial % 2, rng);
    const double exact = ExactTeamPlan(in)->objective;
    const TeamPlan heuristic = HeuristicTeamPlan(in);
    EXPECT_NEAR(TeamObjective(in, heuristic.orders), heuristic.objective, 1e-9 * exact);
    EXPECT_GE(heuristic.objective, exact * (1 - 1e-12)) << "trial " << trial;
    worst = std::max(worst, heuristic.objective / exact - 1);
  }
  EXPECT_LT(worst, 0.02) << "the heuristic's worst gap over 40 homes";
}

TEST(TeamTest, OneRobotIsTheSingleRobotPlan) {
  std::mt19937_64 rng(13);
  const TeamInstance in = RandomTeam(9, 1, rng);
  const auto team = ExactTeamPlan(in);
  const auto single = ExactExpectedTimeOrder(in.ForRobot(0));
  ASSERT_TRUE(team.ok() && single.ok());
  EXPECT_EQ(team->orders[0], single->order);
  EXPECT_DOUBLE_EQ(team->objective, single->objective);
}

// A corridor: locations at x = 1..4 and x = 16..19, one robot at each end. Each searches its
// own side; together they take far less than one robot alone.
TEST(TeamTest, TwoRobotsAtTheEndsOfACorridorEachTakeTheirSide) {
  const std::vector<double> xs = {1, 2, 3, 4, 16, 17, 18, 19};
  TeamInstance in;
  in.probability.assign(xs.size(), 1.0);
  for (double start : {0.0, 20.0}) {
    RobotTimes t;
    std::vector<double> at = {start};
    at.insert(at.end(), xs.begin(), xs.end());
    for (double a : at)
      for (double b : at) t.travel_s.push_back(std::abs(a - b) / 0.5);
    t.search_s.assign(xs.size(), 10);
    in.robots.push_back(t);
  }
  const auto both = ExactTeamPlan(in);
  ASSERT_TRUE(both.ok());
  EXPECT_EQ(both->orders[0], (std::vector<size_t>{0, 1, 2, 3}));
  EXPECT_EQ(both->orders[1], (std::vector<size_t>{7, 6, 5, 4}));
  EXPECT_EQ(HeuristicTeamPlan(in).orders, both->orders);
  TeamInstance alone = in;
  alone.robots.pop_back();
  EXPECT_LT(both->objective, 0.5 * ExactTeamPlan(alone)->objective);
}

TEST(TeamTest, ALocationOnlyOneRobotReachesIsItsAndOneNoneReachesIsLeftOut) {
  std::mt19937_64 rng(14);
  TeamInstance in = RandomTeam(5, 2, rng);
  const size_t n = in.size();
  std::fill(in.probability.begin(), in.probability.end(), 0.5);
  // Location 0: only robot 1 reaches it; location 1: no robot does.
  for (size_t r = 0; r < 2; ++r) {
    for (size_t a = 0; a <= n; ++a) {
      for (size_t loc : {size_t{0}, size_t{1}}) {
        if (loc == 0 && r == 1) continue;
        in.robots[r].travel_s[a * (n + 1) + loc + 1] = kInf;
        in.robots[r].travel_s[(loc + 1) * (n + 1) + a] = kInf;
      }
    }
  }
  for (const TeamPlan& plan : {*ExactTeamPlan(in), HeuristicTeamPlan(in)}) {
    EXPECT_EQ(std::count(plan.orders[1].begin(), plan.orders[1].end(), 0u), 1);
    EXPECT_EQ(std::count(plan.orders[0].begin(), plan.orders[0].end(), 0u), 0);
    for (const auto& order : plan.orders) EXPECT_EQ(std::count(order.begin(), order.end(), 1u), 0);
    EXPECT_EQ(plan.orders[0].size() + plan.orders[1].size(), n - 1);
    EXPECT_TRUE(std::isfinite(plan.objective));
  }
}

TEST(TeamTest, TooManyLocationsOrNoRobotIsAClearError) {
  std::mt19937_64 rng(15);
  TeamInstance in = RandomTeam(6, 2, rng);
  std::fill(in.probability.begin(), in.probability.end(), 0.5);
  const auto big = ExactTeamPlan(in, 5);
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.status().message().find("at most 5 locations; this plan has 6"), std::string::npos);
  in.robots.clear();
  EXPECT_FALSE(ExactTeamPlan(in).ok());
  EXPECT_TRUE(HeuristicTeamPlan(in).orders.empty());
}

}  // namespace
}  // namespace seekd::planner
