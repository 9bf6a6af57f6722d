// The paper's two strategies on the simulator with noise off: each test asserts the sequence of
// robot actions that the rules imply.
#include "seekd/search/strategies.hpp"

#include <gtest/gtest.h>

#include "grid_builder.hpp"
#include "seekd/hw/sim/robot.hpp"

namespace seekd::search {
namespace {

using seekd::testing::GridBuilder;

struct Rig {
  // `planned` is the map the costmap is made from, when it is not the world the robot is in.
  Rig(std::shared_ptr<const maps::OccupancyGrid> grid, maps::Polygon table, Pose2D start,
      std::vector<hw::SimObject> objects = {},
      std::shared_ptr<const maps::OccupancyGrid> planned = nullptr, hw::SimOptions options = {})
      : polygon(table),
        clock(std::make_shared<VirtualClock>()),
        robot(std::make_shared<hw::SimRobot>(hw::SimWorld{grid, {table}, std::move(objects)},
                                             options, start, clock)),
        detector(robot),
        costmap(planned ? *planned : *grid) {}

  StrategyReport Run(Strategy strategy, const StrategyOptions& options = {},
                     hw::Detector* with_detector = nullptr, std::stop_token stop = {},
                     const maps::CameraModel* camera = nullptr,
                     maps::LevelCoverage* coverage = nullptr,
                     std::vector<std::size_t> level_order = {}) {
    StrategyContext ctx{
        "table",
        polygon,
        {"keys", "phone"},
        *robot,
        with_detector ? *with_detector : detector,
        costmap,
        rng,
        stop,
        [](double) { return std::chrono::steady_clock::now() + std::chrono::seconds(5); },
        [this](const StrategyEvent& e) { events.push_back(e); }};
    ctx.camera = camera;
    ctx.coverage = coverage;
    ctx.level_order = std::move(level_order);
    return SearchLocation(strategy, ctx, options);
  }

  int Count(const std::string& action) const {
    const auto a = robot->actions();
    return static_cast<int>(std::count(a.begin(), a.end(), action));
  }

  maps::Polygon polygon;
  std::shared_ptr<VirtualClock> clock;
  std::shared_ptr<hw::SimRobot> robot;
  hw::SimDetector detector;
  maps::Costmap costmap;
  std::mt19937_64 rng{5};
  std::vector<StrategyEvent> events;
};

TEST(StrategiesStepByStepTest, FullLapEndsWithinTwoMetresAfterFourStops) {
  // A 1.2 x 0.8 m table in the middle of an empty 6 x 6 m room; the robot starts 0.8 m below it,
  // facing it.
  GridBuilder b(6, 6);
  const maps::Polygon table = b.Table(2.4, 2.6, 3.6, 3.4);
  Rig rig(b.Build(), table, {3.0, 1.8, M_PI / 2}, {{"keys", {3.5, 3.3}}});
  const StrategyReport report = rig.Run(Strategy::kStepByStep);
  ASSERT_TRUE(report.status.ok()) << report.status.ToString();
  EXPECT_NE(report.ended_because.find("lap done"), std::string::npos) << report.ended_because;
  const auto actions = rig.robot->actions();
  // Stop 1: face the centre (already facing it), approach to 0.30 m, look; then turn right and
  // drive 1 m.
  ASSERT_GE(actions.size(), 5u);
  EXPECT_EQ(actions[1], "approach 0.30");
  EXPECT_EQ(actions[2], "detect");
  EXPECT_EQ(actions[3], "rotate -1.571");
  EXPECT_EQ(actions[4], "drive 1.00");
  // The lap ends at the first stop, from the fourth on, within 2 m of the start (the arrival
  // point (3.0, 1.8)): here the stops go round the east side, stops 4-6 lie 2.1 m away on the
  // far side and stop 7 is back within 2 m.
  std::vector<Eigen::Vector2d> stops;
  for (const auto& e : rig.events) {
    if (e.kind == StrategyEvent::Kind::kLooked) stops.push_back(e.pose.xy());
  }
  ASSERT_EQ(static_cast<int>(stops.size()), report.looks);
  ASSERT_GE(stops.size(), 4u);
  const Eigen::Vector2d start(3.0, 1.8);
  for (size_t k = 3; k + 1 < stops.size(); ++k) EXPECT_GT((stops[k] - start).norm(), 2.0) << k;
  EXPECT_LE((stops.back() - start).norm(), 2.0);
  EXPECT_EQ(report.looks, 7);
  EXPECT_EQ(rig.Count("detect"), 7);
  EXPECT_EQ(rig.Count("rotate -1.571"), 6);  // one right turn after every stop but the last
  EXPECT_EQ(rig.Count("obstructed"), 0);
  // The keys (at the table's top-right corner) are seen on the way round.
  bool seen = false;
  for (const auto& e : rig.events) {
    for (const auto& d : e.detections) seen = seen || d.object == "keys";
  }
  EXPECT_TRUE(seen);
  // Six empty looks of 6 s and at least one hit of 1.5 s, plus the driving.
  EXPECT_GT(rig.clock->NowS(), 6 * 6.0 + 1.5);
}

// The table as a cabinet with a shelf under its top. A camera model with a head that tilts, on a
// robot whose camera does not: each look is made and says so, but nothing is counted seen (where
// the camera pointed is not known), so the levels stay unseen and the lap runs to its end. The
// same model on a fixed camera (one pitch) looks once per stop and counts what it sees.
TEST(StrategiesStepByStepTest, AHeadThatDoesNotTiltCountsNothingSeen) {
  GridBuilder b(6, 6);
  const maps::Polygon table = b.Table(2.4, 2.6, 3.6, 3.4);
  Rig rig(b.Build(), table, {3.0, 1.8, M_PI / 2});
  const maps::LevelStack cabinet = {{0.1, table, {}}, {0.5, table, {}}};
  maps::CameraModel camera = hw::CameraModelOf(hw::SimOptions{});
  camera.pitch_min_rad = 0;
  camera.pitch_max_rad = 0.9;
  maps::LevelCoverage coverage(cabinet);
  const StrategyReport report = rig.Run(Strategy::kStepByStep, {}, nullptr, {}, &camera, &coverage);
  ASSERT_TRUE(report.status.ok()) << report.status.ToString();
  EXPECT_NE(report.ended_because.find("lap done"), std::string::npos) << report.ended_because;
  EXPECT_EQ(rig.Count("detect"), report.looks);
  ASSERT_GT(report.looks, 0);
  for (const auto& e : rig.events) {
    if (e.kind != StrategyEvent::Kind::kLooked) continue;
    EXPECT_NE(e.message.find("the head did not tilt"), std::string::npos) << e.message;
  }
  EXPECT_DOUBLE_EQ(coverage.SeenShare(0), 0);
  EXPECT_DOUBLE_EQ(coverage.SeenShare(1), 0);

  Rig fixed(b.Build(), table, {3.0, 1.8, M_PI / 2});
  const maps::CameraModel one_pitch = hw::CameraModelOf(hw::SimOptions{});
  maps::LevelCoverage seen(cabinet);
  ASSERT_TRUE(fixed.Run(Strategy::kStepByStep, {}, nullptr, {}, &one_pitch, &seen).status.ok());
  EXPECT_EQ(fixed.Count("tilt 0.35"), 0);
  EXPECT_GT(seen.SeenShare(1), 0.9);  // the top, from all round
}

// A simulated robot whose head tilts from level to 0.9 rad down (its camera 1.0 m up).
hw::SimOptions TiltingHead() {
  hw::SimOptions options;
  options.camera_pitch_min_rad = 0;
  options.camera_pitch_max_rad = 0.9;
  return options;
}

// The table as a cabinet 0.8 m deep with a shelf at 0.1 m under its top at 0.5 m, and a robot
// whose head tilts (camera 1.0 m up). Approached to 0.30 m the camera stands 0.55 m from the
// front and sees only 0.44 m into the shelf (0.4 / 0.5 of its distance); the stop stands back to
// 1.0 m (0.8 * 0.5 / 0.4), an approach to 0.75 m, and its first looks see most of the shelf.
TEST(StrategiesStepByStepTest, AStopStandsBackToSeeUnderTheLevelAbove) {
  GridBuilder b(6, 6);
  const maps::Polygon table = b.Table(2.4, 2.6, 3.6, 3.4);
  const hw::SimOptions tilting = TiltingHead();
  Rig rig(b.Build(), table, {3.0, 1.8, M_PI / 2}, {}, nullptr, tilting);
  const maps::CameraModel camera = hw::CameraModelOf(tilting);
  maps::LevelCoverage coverage({{0.1, table, {}}, {0.5, table, {}}});
  ASSERT_TRUE(rig.Run(Strategy::kStepByStep, {}, nullptr, {}, &camera, &coverage).status.ok());
  const auto actions = rig.robot->actions();
  ASSERT_GE(actions.size(), 3u);
  EXPECT_EQ(actions[1], "approach 0.30");
  ASSERT_EQ(actions[2].rfind("approach ", 0), 0u) << actions[2];
  EXPECT_NEAR(std::stod(actions[2].substr(9)), 0.75, 0.04) << actions[2];
  const StrategyEvent* first = nullptr;
  for (const auto& e : rig.events) {
    if (e.kind == StrategyEvent::Kind::kLooked && first == nullptr) first = &e;
  }
  ASSERT_NE(first, nullptr);
  ASSERT_EQ(first->level_shares.size(), 2u);
  // The first stop's looks (from where it stood back) see nearly all of the shelf.
  double shelf_seen = 0;
  for (const auto& e : rig.events) {
    if (e.kind != StrategyEvent::Kind::kLooked || (e.pose.xy() - first->pose.xy()).norm() > 1e-6)
      continue;
    shelf_seen = std::max(shelf_seen, e.level_shares[0]);
  }
  EXPECT_GT(shelf_seen, 0.75);
}

// The levels are looked at in the order given (the most likely to hold a target first): by
// default the top, then the shelf under it at a steeper pitch; given the shelf first, the first
// look is the shelf's.
TEST(StrategiesStepByStepTest, AStopLooksAtTheLevelsInTheOrderGiven) {
  GridBuilder b(6, 6);
  const maps::Polygon table = b.Table(2.4, 2.6, 3.6, 3.4);
  const hw::SimOptions tilting = TiltingHead();
  const maps::CameraModel camera = hw::CameraModelOf(tilting);
  auto first_two_pitches = [&](const std::vector<std::size_t>& order) {
    Rig rig(b.Build(), table, {3.0, 1.8, M_PI / 2}, {}, nullptr, tilting);
    maps::LevelCoverage coverage({{0.1, table, {}}, {0.5, table, {}}});
    EXPECT_TRUE(
        rig.Run(Strategy::kStepByStep, {}, nullptr, {}, &camera, &coverage, order).status.ok());
    std::vector<double> pitches;
    for (const auto& e : rig.events) {
      if (e.kind == StrategyEvent::Kind::kLooked && pitches.size() < 2)
        pitches.push_back(*e.pitch_rad);
    }
    return pitches;
  };
  const auto top_first = first_two_pitches({});
  const auto shelf_first = first_two_pitches({0, 1});
  ASSERT_EQ(top_first.size(), 2u);
  ASSERT_GE(shelf_first.size(), 1u);
  EXPECT_LT(top_first[0], top_first[1]);  // the top, then the shelf
  // The shelf first, at a steeper pitch than the top's (from there it sees the top as well).
  EXPECT_GT(shelf_first[0], top_first[0] + 0.1);
}

TEST(StrategiesStepByStepTest, ObstructionSendsItBackToTurnLeftThenEnds) {
  // The table stands against the right-hand wall: going right (clockwise seen from above, the
  // robot is below the table facing up, so right is east) runs into the wall.
  GridBuilder b(5, 5);
  const maps::Polygon table = b.Table(3.6, 2.0, 4.95, 3.0);
  Rig rig(b.Build(), table, {4.0, 1.3, M_PI / 2});
  const StrategyReport report = rig.Run(Strategy::kStepByStep);
  ASSERT_TRUE(report.status.ok()) << report.status.ToString();
  EXPECT_EQ(report.ended_because, "sent to the start a second time");
  const auto actions = rig.robot->actions();
  // First obstruction, then back to the start with the navigation stack, then turns to the left.
  const auto back = std::find(actions.begin(), actions.end(), "navigate 4.00 1.30");
  ASSERT_NE(back, actions.end());
  EXPECT_TRUE(std::find(actions.begin(), back, "rotate -1.571") !=
              back);  // right before the return
  EXPECT_TRUE(std::find(back, actions.end(), "rotate 1.571") != actions.end());  // left after it
  EXPECT_EQ(std::count(back, actions.end(), std::string("rotate -1.571")), 0);
  int obstructions = 0, returns = 0;
  for (const auto& e : rig.events) {
    obstructions += e.kind == StrategyEvent::Kind::kObstructed;
    returns += e.kind == StrategyEvent::Kind::kReturnedToStart;
  }
  EXPECT_EQ(obstructions, 2);
  EXPECT_EQ(returns, 1);
}

TEST(StrategiesCostmapTest, ADriveIsBlockedWhereTheRobotDoesNotFit) {
  // A 5 x 5 m room with a block from x = 2.0 to 2.5 m; the robot's radius is 0.25 m.
  GridBuilder b(5, 5);
  b.Block(2.0, 2.0, 2.5, 3.0);
  const maps::Costmap costmap(*b.Build());
  EXPECT_TRUE(CostmapBlocksDrive(costmap, {1.0, 2.5, 0}, 1.0));      // east, into the block
  EXPECT_FALSE(CostmapBlocksDrive(costmap, {1.0, 2.5, 0}, 0.6));     // stops short of it
  EXPECT_FALSE(CostmapBlocksDrive(costmap, {1.0, 2.5, M_PI}, 0.7));  // west, open floor
  EXPECT_TRUE(CostmapBlocksDrive(costmap, {1.0, 2.5, M_PI}, 1.0));   // west, into the wall
  // From a cell too close to the block (0.1 m away), moving away is allowed, into it is not.
  EXPECT_FALSE(CostmapBlocksDrive(costmap, {1.9, 2.5, M_PI}, 0.5));
  EXPECT_TRUE(CostmapBlocksDrive(costmap, {1.9, 2.5, 0}, 0.3));
}

TEST(StrategiesStepByStepTest, TheCostmapStopsADriveTheSensorDoesNotSee) {
  // The map the robot plans on marks a no-go strip right of the table (say a glass door) that
  // the robot's sensor cannot see: the strategy must not drive into it.
  GridBuilder world(6, 6);
  const maps::Polygon table = world.Table(2.4, 2.6, 3.6, 3.4);
  GridBuilder planned(6, 6);
  planned.Table(2.4, 2.6, 3.6, 3.4);
  planned.Block(3.8, 1.0, 4.0, 3.0);
  Rig rig(world.Build(), table, {3.0, 1.8, M_PI / 2}, {}, planned.Build());
  const StrategyReport report = rig.Run(Strategy::kStepByStep);
  ASSERT_TRUE(report.status.ok()) << report.status.ToString();
  ASSERT_FALSE(rig.events.empty());
  const auto obstructed = std::find_if(rig.events.begin(), rig.events.end(), [](const auto& e) {
    return e.kind == StrategyEvent::Kind::kObstructed;
  });
  ASSERT_NE(obstructed, rig.events.end());
  EXPECT_EQ(obstructed->message, "the costmap shows an obstacle ahead");
  // Never inside the strip, nor within the robot's radius of it (it may go round its end).
  for (const auto& e : rig.events) {
    const double dx = std::max({3.8 - e.pose.x, 0.0, e.pose.x - 4.0});
    const double dy = std::max({1.0 - e.pose.y, 0.0, e.pose.y - 3.0});
    EXPECT_GE(std::hypot(dx, dy), 0.25 - 0.05) << e.pose.x << ", " << e.pose.y;
  }
  EXPECT_EQ(rig.Count("obstructed"), 0);  // the sensor never had to stop a drive
}

// A detector that asks for a stop while it looks, as a cancel arriving mid-detection would.
class StoppingDetector final : public hw::Detector {
 public:
  StoppingDetector(hw::Detector& inner, std::stop_source& source)
      : inner_(inner), source_(source) {}
  Result<std::vector<hw::Detection>> Detect(const std::vector<std::string>& targets,
                                            double budget_s, hw::Deadline deadline) override {
    source_.request_stop();
    return inner_.Detect(targets, budget_s, deadline);
  }

 private:
  hw::Detector& inner_;
  std::stop_source& source_;
};

// Regression: after a stop requested during a detection, the strategy still
// turned and drove on to its next stop before it noticed.
TEST(StrategiesStepByStepTest, NoMotionStartsAfterAStopIsRequested) {
  GridBuilder b(6, 6);
  const maps::Polygon table = b.Table(2.4, 2.6, 3.6, 3.4);
  Rig rig(b.Build(), table, {3.0, 1.8, M_PI / 2});
  std::stop_source source;
  StoppingDetector stopping(rig.detector, source);
  const StrategyReport report = rig.Run(Strategy::kStepByStep, {}, &stopping, source.get_token());
  EXPECT_EQ(report.status.code(), StatusCode::kCancelled);
  const auto actions = rig.robot->actions();
  const auto detect = std::find(actions.begin(), actions.end(), "detect");
  ASSERT_NE(detect, actions.end());
  EXPECT_EQ(detect + 1, actions.end()) << "a motion came after the stop: " << *(detect + 1);
}

TEST(StrategiesPrecomputedPointsTest, VisitsEightPointsSortedByAngleFromTheNearest) {
  GridBuilder b(6, 6);
  const maps::Polygon table = b.Table(2.4, 2.6, 3.6, 3.4);
  Rig rig(b.Build(), table, {3.0, 1.8, M_PI / 2}, {{"phone", {2.5, 2.7}}});
  const StrategyReport report = rig.Run(Strategy::kPrecomputedPoints);
  ASSERT_TRUE(report.status.ok());
  EXPECT_EQ(report.points_skipped, 0);
  EXPECT_EQ(report.looks, 8);
  // The navigation goals, in order, go round the centre by increasing angle (once round).
  std::vector<double> angles;
  for (const auto& a : rig.robot->actions()) {
    double x, y;
    if (std::sscanf(a.c_str(), "navigate %lf %lf", &x, &y) == 2)
      angles.push_back(std::atan2(y - 3.0, x - 3.0));
  }
  ASSERT_EQ(angles.size(), 8u);
  int wraps = 0;
  for (size_t i = 1; i < angles.size(); ++i) wraps += angles[i] < angles[i - 1];
  EXPECT_LE(wraps, 1);  // sorted, starting anywhere on the circle
  // Each point: navigate, face the centre, approach, look.
  EXPECT_EQ(rig.Count("approach 0.30"), 8);
  EXPECT_EQ(rig.Count("detect"), 8);
}

TEST(StrategiesPrecomputedPointsTest, SkipsPointsItCannotReach) {
  // A closed box of free space beside the table holds band points that cannot be reached.
  GridBuilder b(6, 6);
  const maps::Polygon table = b.Table(2.4, 2.6, 3.6, 3.4);
  b.Block(3.7, 2.2, 3.75, 3.8)
      .Block(4.8, 2.2, 4.85, 3.8)
      .Block(3.7, 2.2, 4.85, 2.25)
      .Block(3.7, 3.75, 4.85, 3.8);
  Rig rig(b.Build(), table, {3.0, 1.8, M_PI / 2});
  StrategyOptions options;
  options.precomputed_points = 24;  // enough that some fall in the box
  const StrategyReport report = rig.Run(Strategy::kPrecomputedPoints, options);
  ASSERT_TRUE(report.status.ok());
  EXPECT_GT(report.points_skipped, 0);
  int skipped_events = 0;
  for (const auto& e : rig.events) skipped_events += e.kind == StrategyEvent::Kind::kPointSkipped;
  EXPECT_EQ(skipped_events, report.points_skipped);
  EXPECT_EQ(report.looks, 24 - report.points_skipped);
}

}  // namespace
}  // namespace seekd::search
