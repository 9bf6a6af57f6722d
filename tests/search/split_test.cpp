// The split of a home between robots of different paces: a faster robot, or one with a better
// detector, takes more of the locations; equal paces split as the request's own.
#include <gtest/gtest.h>

#include "grid_builder.hpp"
#include "seekd/search/planning.hpp"

namespace seekd::search {
namespace {

using seekd::testing::GridBuilder;

// A 13 m x 4 m room with five small tables along its middle, equally likely to hold the target.
World Corridor() {
  GridBuilder grid(13, 4);
  World world;
  world.map.id = "room";
  world.map.name = "room";
  world.targets = {"keys"};
  for (int i = 0; i < 5; ++i) {
    const double x = 2.0 + 2.0 * i;
    storage::LocationRecord location;
    location.id = "table-" + std::to_string(i);
    location.map_id = "room";
    location.spec.name = location.id;
    location.spec.polygon = grid.Table(x - 0.2, 1.8, x + 0.2, 2.2);
    world.locations.push_back(location);
    world.probabilities[location.id] = {0.15};
  }
  const auto built = grid.Build();
  world.map.info = built->info();
  world.costmap = std::make_shared<const maps::Costmap>(*built);
  return world;
}

PlanRequest Request() {
  PlanRequest r;
  r.map = "room";
  r.targets = {"keys"};
  r.cost = planner::CostFunction::kExpectedTime;
  r.distance = DistanceKind::kPath;
  return r;
}

struct Shares {
  size_t first = 0, second = 0;
};

// Both robots start at the room's west end.
Shares Split(const RobotPace& first, const RobotPace& second) {
  World world = Corridor();
  CostmapCache cache;
  const Eigen::Vector2d start{0.6, 1.0};
  const auto shares = SplitBetween(world, cache, Request(),
                                   {{start, {}, first}, {start, {}, second}}, world.probabilities);
  EXPECT_EQ(shares.size(), 2u);
  EXPECT_EQ(shares[0].size() + shares[1].size(), 5u) << "every table in one share";
  return {shares[0].size(), shares[1].size()};
}

// `better` takes more of the tables than `worse`, whether it is the first robot or the second.
void ExpectTakesMore(const RobotPace& better, const RobotPace& worse) {
  const Shares second = Split(worse, better);
  EXPECT_GT(second.second, second.first);
  const Shares first = Split(better, worse);
  EXPECT_GT(first.first, first.second);
}

TEST(SplitTest, TheFasterRobotTakesMoreOfTheLocations) {
  RobotPace fast;
  fast.speed_mps = 1.2;
  fast.angular_rps = 3.2;
  ExpectTakesMore(fast, RobotPace{});
}

TEST(SplitTest, TheRobotWithTheBetterDetectorTakesMoreOfTheLocations) {
  RobotPace poor;
  poor.detector.detection = 0.3;
  poor.detector.false_alarm = 0.01;
  ExpectTakesMore(RobotPace{}, poor);
}

TEST(SplitTest, EqualDetectorsSplitAsTheRequestsOwnWhateverTheirModel) {
  RobotPace plain, sure;
  sure.detector.detection = 1.0;
  sure.detector.false_alarm = 0;
  const Shares a = Split(plain, plain);
  const Shares b = Split(sure, sure);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
}

TEST(SplitTest, APlanForSeveralUsesEachRobotsPaceForItsShare) {
  World world = Corridor();
  CostmapCache cache;
  RobotPace fast;
  fast.speed_mps = 1.2;
  fast.angular_rps = 3.2;
  const Eigen::Vector2d start{0.6, 1.0};
  const auto plans = PlanTeam(world, cache, Request(), {start, start}, {RobotPace{}, fast});
  ASSERT_TRUE(plans.ok()) << plans.status().message();
  ASSERT_EQ(plans->size(), 2u);
  const auto& slow_plan = (*plans)[0].plan;
  const auto& fast_plan = (*plans)[1].plan;
  EXPECT_GT(fast_plan.steps.size(), slow_plan.steps.size());
  // Its travel is timed at its own speed: 1.2 m/s, not the request's 0.3.
  ASSERT_FALSE(fast_plan.steps.empty());
  EXPECT_NEAR(fast_plan.total_time_s * 1.2, fast_plan.total_distance_m, 1e-6);
}

}  // namespace
}  // namespace seekd::search
