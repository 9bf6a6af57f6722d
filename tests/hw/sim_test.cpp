// The simulator: exact with noise off, seeded with noise on, and a camera that sees only what is
// in its field of view, in range and not behind a wall.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "grid_builder.hpp"
#include "mock_robot.hpp"
#include "seekd/hw/guarded.hpp"
#include "seekd/hw/sim/robot.hpp"

namespace seekd::hw {
namespace {

using seekd::testing::GridBuilder;

Deadline Soon() { return std::chrono::steady_clock::now() + std::chrono::seconds(5); }

struct SimTest : ::testing::Test {
  std::shared_ptr<SimRobot> Make(SimOptions options, Pose2D start = {1.0, 1.0, 0}) {
    GridBuilder b(8, 4);
    b.Block(4.0, 0, 4.1, 3.0);  // a wall with a gap at the top
    table = b.Table(6.0, 1.0, 7.0, 1.6);
    return std::make_shared<SimRobot>(SimWorld{b.Build(), {table}, {{"keys", {6.5, 1.5}}}}, options,
                                      start, std::make_shared<VirtualClock>());
  }
  maps::Polygon table;
};

TEST_F(SimTest, NavigationWithoutNoiseIsExact) {
  auto robot = Make({});
  ASSERT_TRUE(robot->NavigateTo({5.0, 1.0, 0}, Soon(), {}).ok());
  const Pose2D p = robot->true_pose();
  EXPECT_NEAR(p.x, 5.0, 1e-9);
  EXPECT_NEAR(p.y, 1.0, 1e-9);
  EXPECT_NEAR(robot->GetPose(Soon())->x, 5.0, 1e-9);
  // Round the wall through the gap: much longer than the 4 m straight line.
  EXPECT_GT(robot->stats().distance_m, 6.0);
  EXPECT_GT(robot->clock()->NowS(), robot->stats().distance_m / 0.3);
  EXPECT_EQ(robot->stats().localisation_losses, 0);
  // No path into a wall.
  EXPECT_EQ(robot->NavigateTo({4.05, 1.0, 0}, Soon(), {}).code(), StatusCode::kFailedPrecondition);
}

TEST_F(SimTest, DrivingIntoAWallIsObstructed) {
  auto robot = Make({}, {3.0, 1.0, 0});
  EXPECT_TRUE(*robot->ObstructionAhead(1.0, Soon()));
  const Status s = robot->DriveStraight(1.0, Soon());
  EXPECT_EQ(s.code(), StatusCode::kAborted);
  EXPECT_LT(robot->true_pose().x, 3.8);  // stopped short of the wall (x = 4.0) by the radius
}

TEST_F(SimTest, ApproachStopsAtTheRequestedDistance) {
  auto robot = Make({}, {5.0, 1.3, 0});  // facing the table's left side (x = 6.0)
  ASSERT_TRUE(robot->ApproachSurface(0.3, Soon()).ok());
  // Front of the robot (radius 0.25) 0.30 m from the surface: centre at 6.0 - 0.55, to a cell.
  EXPECT_NEAR(robot->true_pose().x, 5.45, 0.05);
  auto wall = Make({}, {5.0, 1.3, M_PI});  // facing the wall (x = 4.1), 0.9 m away
  ASSERT_TRUE(wall->ApproachSurface(0.3, Soon()).ok());
  EXPECT_NEAR(wall->true_pose().x, 4.1 + 0.55, 0.05);
  auto open = Make({}, {2.0, 3.5, -M_PI / 2});  // facing down an empty 3 m
  EXPECT_EQ(open->ApproachSurface(0.3, Soon()).code(), StatusCode::kFailedPrecondition);
}

TEST_F(SimTest, CameraSeesOnlyWhatIsInViewInRangeAndNotBehindAWall) {
  auto facing = Make({}, {5.4, 1.3, 0});
  SimDetector eye(facing);
  auto seen = eye.Detect({"keys"}, 6.0, Soon());
  ASSERT_EQ(seen->size(), 1u);
  EXPECT_EQ((*seen)[0].object, "keys");
  EXPECT_NEAR(facing->clock()->NowS(), 1.5, 1e-9);  // detect_time_s, not the whole budget
  // Not a target: not reported.
  EXPECT_TRUE(eye.Detect({"glasses"}, 6.0, Soon())->empty());
  // Looking away.
  auto away = Make({}, {5.4, 1.3, M_PI});
  EXPECT_TRUE(SimDetector(away).Detect({"keys"}, 6.0, Soon())->empty());
  EXPECT_NEAR(away->clock()->NowS(), 6.0, 1e-9);  // an empty look takes the whole budget
  // Out of range (2.5 m) and behind the wall.
  auto far = Make({}, {3.5, 1.5, 0});
  EXPECT_TRUE(SimDetector(far).Detect({"keys"}, 6.0, Soon())->empty());
}

// The table (6.0..7.0 x 1.0..1.6) as a cabinet: a shelf at 0.1 m under its top at 0.5 m, the keys
// on the shelf at (6.2, 1.3). From (5.45, 1.3), facing it, the camera 1 m up: the keys are
// 0.75 m away and 0.9 m down (50 degrees), and the sight line leaves the cabinet's side
// (x = 6.0) at 0.1 + 0.9 * 0.2 / 0.75 = 0.34 m, under the top: in view once the head tilts down
// far enough (a 20-degree pitch sees down to 20 + 23.5 = 43.5 degrees).
TEST_F(SimTest, AnObjectOnAShelfIsSeenOnlyWhereTheTiltedCameraSeesThatShelf) {
  SimOptions options;
  options.camera_pitch_min_rad = 0.35;
  options.camera_pitch_max_rad = 1.0;
  GridBuilder b(8, 4);
  const maps::Polygon cabinet = b.Table(6.0, 1.0, 7.0, 1.6);
  SimWorld world{b.Build(), {cabinet}, {{"keys", {6.2, 1.3}, 0.1}}};
  world.levels = {{{0.1, cabinet, {}}, {0.5, cabinet, {}}}};
  auto robot = std::make_shared<SimRobot>(world, options, Pose2D{5.45, 1.3, 0},
                                          std::make_shared<VirtualClock>());
  SimDetector eye(robot);
  EXPECT_TRUE(eye.Detect({"keys"}, 6.0, Soon())->empty());
  ASSERT_TRUE(robot->TiltCamera(0.9, Soon()).ok());
  EXPECT_DOUBLE_EQ(robot->pitch(), 0.9);
  auto seen = eye.Detect({"keys"}, 6.0, Soon());
  ASSERT_EQ(seen->size(), 1u);
  EXPECT_EQ((*seen)[0].height_m, 0.1);
  // Keys 0.6 m in from the side: the sight line climbs to 0.1 + 0.9 * 0.6 / 1.15 = 0.57 m before
  // it leaves the cabinet, above its top: hidden by it.
  world.objects = {{"keys", {6.6, 1.3}, 0.1}};
  auto deep = std::make_shared<SimRobot>(world, options, Pose2D{5.45, 1.3, 0},
                                         std::make_shared<VirtualClock>());
  ASSERT_TRUE(deep->TiltCamera(0.9, Soon()).ok());
  EXPECT_TRUE(SimDetector(deep).Detect({"keys"}, 6.0, Soon())->empty());
  // The head's range is enforced, and a fixed camera does not tilt.
  EXPECT_EQ(robot->TiltCamera(1.2, Soon()).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Make({})->TiltCamera(0.5, Soon()).code(), StatusCode::kUnimplemented);
}

TEST(SimDetectionProbabilityTest, IsLinearBetweenPointsAndFlatBeyondThem) {
  const std::vector<DetectionPoint> curve{{0.05, 0.1}, {0.2, 0.4}, {0.4, 0.6}};
  EXPECT_DOUBLE_EQ(DetectionProbability(curve, 0.01), 0.1);
  EXPECT_DOUBLE_EQ(DetectionProbability(curve, 0.05), 0.1);
  EXPECT_NEAR(DetectionProbability(curve, 0.125), 0.25, 1e-12);
  EXPECT_NEAR(DetectionProbability(curve, 0.3), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(DetectionProbability(curve, 0.9), 0.6);
}

// A measured curve: the same object is seen far more often from near than from far. A 0.2 m
// object in a 60-degree view is 0.346 of the frame at 0.5 m (P = 0.55 on this curve) and 0.087
// at 2 m (P = 0.17).
TEST_F(SimTest, AMeasuredCurveMakesNearObjectsEasierToSeeThanFarOnes) {
  SimOptions o;
  o.noise = true;
  o.false_alarm_rate = 0;
  o.detection_curve = {{0.05, 0.1}, {0.2, 0.4}, {0.4, 0.6}};
  auto seen_from = [&](double x) {
    auto robot = Make(o, {x, 1.5, 0});
    SimDetector eye(robot);
    int seen = 0;
    for (int i = 0; i < 400; ++i) seen += eye.Detect({"keys"}, 1.0, Soon())->empty() ? 0 : 1;
    return seen;
  };
  const double near = 0.4 + (0.3464 - 0.2) / 0.2 * 0.2;   // 0.5 m
  const double far = 0.1 + (0.0866 - 0.05) / 0.15 * 0.3;  // 2 m
  const int from_near = seen_from(6.0), from_far = seen_from(4.5);
  // Within four standard deviations of 400 tosses.
  EXPECT_NEAR(from_near, 400 * near, 4 * std::sqrt(400 * near * (1 - near))) << near;
  EXPECT_NEAR(from_far, 400 * far, 4 * std::sqrt(400 * far * (1 - far))) << far;
}

TEST_F(SimTest, NoiseIsSeededAndCausesLosses) {
  SimOptions noisy;
  noisy.noise = true;
  noisy.loss_per_m = 0.5;  // a loss on most legs
  noisy.seed = 42;
  auto run = [&](std::uint64_t seed) {
    SimOptions o = noisy;
    o.seed = seed;
    auto robot = Make(o);
    for (int i = 0; i < 4; ++i) {
      (void)robot->NavigateTo({i % 2 ? 1.0 : 3.0, 1.0 + 0.3 * i, 0}, Soon(), {});
    }
    return std::pair{robot->actions(), robot->stats().localisation_losses};
  };
  const auto a = run(42), b = run(42), c = run(7);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_GT(a.second, 0);
  EXPECT_TRUE(a.first != c.first || a.second != c.second);
}

TEST_F(SimTest, BackingUpStopsAtAWallAsDrivingForwardDoes) {
  auto robot = Make({}, {4.6, 1.0, 0});  // the wall (x = 4.0 - 4.1) 0.5 m behind
  const Status s = robot->DriveStraight(-1.0, Soon());
  EXPECT_EQ(s.code(), StatusCode::kAborted) << s.ToString();
  EXPECT_GT(robot->true_pose().x, 4.1 + 0.2);  // stopped short of the wall by about the radius
  EXPECT_LT(robot->true_pose().x, 4.6);
  ASSERT_TRUE(Make({}, {3.0, 1.0, 0})->DriveStraight(-0.5, Soon()).ok());
}

// The localisation error stays bounded over a long search, as a localiser keeps it; with no
// correction it grows as a random walk does.
TEST_F(SimTest, TheLocalisationErrorStaysBoundedWithCorrection) {
  auto error_after_long_drive = [&](double correction_per_m) {
    SimOptions o;
    o.noise = true;
    o.loss_per_m = 0;
    o.drift_per_m = 0.05;
    o.correction_per_m = correction_per_m;
    double worst = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      o.seed = seed;
      auto robot = Make(o);
      for (int leg = 0; leg < 200; ++leg) {  // 200 legs of 2 m, 400 m in all
        const double x = leg % 2 ? 1.0 : 3.0;
        (void)robot->NavigateTo({x, 1.0, 0}, Soon(), {});
      }
      const Pose2D truth = robot->true_pose(), believed = *robot->GetPose(Soon());
      worst = std::max(worst, std::hypot(truth.x - believed.x, truth.y - believed.y));
    }
    return worst;
  };
  EXPECT_LT(error_after_long_drive(0.3), 0.3);
  EXPECT_GT(error_after_long_drive(0.0), 0.5);
}

// Noise that only drifts, fast and uncorrected: no losses.
SimOptions DriftOnly() {
  SimOptions o;
  o.noise = true;
  o.loss_per_m = 0;
  o.drift_per_m = 0.5;
  o.correction_per_m = 0;
  return o;
}

TEST_F(SimTest, AFullTurnInPlaceReLocalises) {
  const SimOptions o = DriftOnly();
  auto robot = Make(o);
  (void)robot->NavigateTo({3.0, 1.0, 0}, Soon(), {});
  auto error = [&] {
    const Pose2D truth = robot->true_pose(), believed = *robot->GetPose(Soon());
    return std::hypot(truth.x - believed.x, truth.y - believed.y);
  };
  const double before = error();
  ASSERT_GT(before, 0.05);
  ASSERT_TRUE(robot->Rotate(2 * M_PI, Soon()).ok());
  EXPECT_NEAR(error(), before * o.relocalise_keep, 1e-9);
}

// A robot places what it sees from where it believes it is: with the localisation off by some
// decimetres, the sighting is off by the same, as a real robot's would be.
TEST_F(SimTest, DetectionsArePlacedFromTheBelievedPose) {
  SimOptions o = DriftOnly();
  o.detect_probability = 1;
  o.false_alarm_rate = 0;
  o.camera_range_m = 10;
  o.camera_fov_rad = 2 * M_PI;
  // Back and forth along y = 3 on the keys' side of the wall: the true pose stays where the
  // keys are in view whatever the drift drew, and the error grows with each metre.
  auto robot = Make(o, {5.0, 3.0, 0});
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(robot->DriveStraight(1.0, Soon()).ok());
    ASSERT_TRUE(robot->DriveStraight(-1.0, Soon()).ok());
  }
  const Pose2D truth = robot->true_pose(), believed = *robot->GetPose(Soon());
  const Eigen::Vector2d error = truth.xy() - believed.xy();
  ASSERT_GT(error.norm(), 0.2) << "the drive should have left a localisation error";
  SimDetector detector(robot);
  const auto seen = detector.Detect({"keys"}, 1.0, Soon());
  ASSERT_TRUE(seen.ok());
  ASSERT_EQ(seen->size(), 1u);
  const Eigen::Vector2d expected = Eigen::Vector2d(6.5, 1.5) - error;
  EXPECT_LT(((*seen)[0].position - expected).norm(), 0.15)
      << "placed at " << (*seen)[0].position.transpose() << ", believed frame puts it at "
      << expected.transpose();
}

// Placing the robot at the start is a capability: the simulator has it, through the guard too;
// a robot without it says so, and nothing moves it.
TEST_F(SimTest, PlacingIsASimulatorCapability) {
  auto sim = Make({});
  GuardedRobot guarded(sim);
  ASSERT_NE(guarded.placeable(), nullptr);
  ASSERT_TRUE(guarded.placeable()->PlaceAt({2.0, 3.0, 1.0}, Soon()).ok());
  EXPECT_NEAR(sim->true_pose().x, 2.0, 1e-12);
  EXPECT_NEAR(sim->GetPose(Soon())->y, 3.0, 1e-12);
  auto mock = std::make_shared<MockRobot>(Pose2D{1, 1, 0});
  GuardedRobot real(mock);
  EXPECT_EQ(real.placeable(), nullptr);
  EXPECT_NEAR(mock->GetPose(Soon())->x, 1.0, 1e-12);
}

// Paced, a navigation shows: the pose read while it drives follows the path (round the wall,
// through the gap at the top) and the clock runs with it; it ends where and when the unpaced
// one does.
TEST_F(SimTest, APacedNavigationMovesAlongItsPathAsTheClockRuns) {
  SimOptions paced;
  paced.time_scale = 25;
  auto robot = Make(paced);
  auto unpaced = Make({});
  ASSERT_TRUE(unpaced->NavigateTo({5.0, 1.0, 0}, Soon(), {}).ok());
  std::atomic<bool> done = false;
  std::thread drive([&] {
    EXPECT_TRUE(robot->NavigateTo({5.0, 1.0, 0}, Soon(), {}).ok());
    done = true;
  });
  std::vector<Pose2D> seen;
  std::vector<double> times;
  while (!done) {
    seen.push_back(*robot->GetPose(Soon()));
    times.push_back(robot->clock()->NowS());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  drive.join();
  const double total = unpaced->clock()->NowS();
  EXPECT_NEAR(robot->clock()->NowS(), total, 1e-6);
  EXPECT_NEAR(robot->GetPose(Soon())->x, 5.0, 1e-9);
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  EXPECT_TRUE(std::any_of(times.begin(), times.end(),
                          [&](double t) { return t > 0.2 * total && t < 0.8 * total; }));
  // Past the wall's end (y = 3.0) on the way, between the start and the goal in x.
  EXPECT_TRUE(std::any_of(seen.begin(), seen.end(),
                          [](const Pose2D& p) { return p.y > 3.0 && p.x > 1.5 && p.x < 4.5; }));
  // Many places on the way, not a jump to the goal.
  const auto moved = std::count_if(seen.begin() + 1, seen.end(), [&](const Pose2D& p) {
    return (p.xy() - (&p - 1)->xy()).norm() > 1e-6;
  });
  EXPECT_GE(moved, 10);
}

// A stop mid-way leaves a paced robot where it was on its path, the rest of the way not driven.
TEST_F(SimTest, AStopMidWayLeavesAPacedRobotOnItsPath) {
  SimOptions paced;
  paced.time_scale = 25;
  auto robot = Make(paced);
  auto unpaced = Make({});
  ASSERT_TRUE(unpaced->NavigateTo({5.0, 1.0, 0}, Soon(), {}).ok());
  std::thread drive([&] { (void)robot->NavigateTo({5.0, 1.0, 0}, Soon(), {}); });
  while (robot->clock()->NowS() < 1.0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(robot->Stop().ok());
  drive.join();
  EXPECT_LT(robot->clock()->NowS(), 0.5 * unpaced->clock()->NowS());
  const Pose2D at = robot->true_pose();
  EXPECT_GT((at.xy() - Eigen::Vector2d(5.0, 1.0)).norm(), 1.0) << at.x << ", " << at.y;
  EXPECT_NEAR(robot->GetPose(Soon())->x, at.x, 1e-9);
}

// Calls run on kept workers, not a thread each; one stalled past its deadline holds its worker
// only, and the next call is served by another.
TEST(SimGuardedTest, CallsReuseWorkersAndAStalledOneHoldsOnlyItsOwn) {
  class ThreadRecorder final : public Detector {
   public:
    Result<std::vector<Detection>> Detect(const std::vector<std::string>& targets, double,
                                          Deadline) override {
      {
        std::scoped_lock lock(mutex);
        threads.insert(gettid());  // kernel ids: not reused at once, unlike pthread ids
      }
      if (!targets.empty() && targets[0] == "stall") {
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
      }
      return std::vector<Detection>{};
    }
    std::mutex mutex;
    std::set<pid_t> threads;
  };
  auto recorder = std::make_shared<ThreadRecorder>();
  GuardedDetector detector(recorder);
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(detector.Detect({"keys"}, 1.0, Soon()).ok());
  {
    std::scoped_lock lock(recorder->mutex);
    // 50 calls one after another: a few workers (a call may come before the last is idle again)
    EXPECT_LE(recorder->threads.size(), 5u);
  }
  const auto stalled = detector.Detect(
      {"stall"}, 1.0, std::chrono::steady_clock::now() + std::chrono::milliseconds(50));
  EXPECT_EQ(stalled.status().code(), StatusCode::kDeadlineExceeded);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(detector.Detect({"keys"}, 1.0, Soon()).ok());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(400));
}

// A guard told to call on the caller's thread (for the unpaced simulator) does, and a throw
// still becomes INTERNAL; by default it hands each call to a worker. Only the unpaced simulator
// answers at once.
TEST_F(SimTest, TheGuardCallsOnTheCallersThreadWhenToldTo) {
  class Recording final : public Detector {
   public:
    Result<std::vector<Detection>> Detect(const std::vector<std::string>& targets, double,
                                          Deadline) override {
      thread = gettid();
      if (!targets.empty() && targets[0] == "throw") throw std::runtime_error("bad frame");
      return std::vector<Detection>{};
    }
    pid_t thread = 0;
  };
  auto inner = std::make_shared<Recording>();
  GuardedDetector at_once(inner, GuardCalls::kOnCallersThread);
  ASSERT_TRUE(at_once.Detect({"keys"}, 1.0, Soon()).ok());
  EXPECT_EQ(inner->thread, gettid());
  auto thrown = at_once.Detect({"throw"}, 1.0, Soon());
  EXPECT_EQ(thrown.status().code(), StatusCode::kInternal);
  EXPECT_NE(thrown.status().message().find("bad frame"), std::string::npos);
  GuardedDetector on_worker(inner);
  ASSERT_TRUE(on_worker.Detect({"keys"}, 1.0, Soon()).ok());
  EXPECT_NE(inner->thread, gettid());

  SimOptions paced;
  paced.time_scale = 25;
  EXPECT_TRUE(Make({})->AnswersAtOnce());
  EXPECT_FALSE(Make(paced)->AnswersAtOnce());
}

TEST(SimGuardedTest, StallsAndThrowsBecomeStatuses) {
  auto stalling = std::make_shared<MockRobot>();
  stalling->Script("rotate", {{Status::Ok(), 1.0}});
  GuardedRobot guarded(stalling);
  const auto t0 = std::chrono::steady_clock::now();
  const Status s =
      guarded.Rotate(1.0, std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
  EXPECT_EQ(s.code(), StatusCode::kDeadlineExceeded);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(900));

  class ThrowingDetector final : public Detector {
   public:
    Result<std::vector<Detection>> Detect(const std::vector<std::string>&, double,
                                          Deadline) override {
      throw std::runtime_error("camera unplugged");
    }
  };
  GuardedDetector detector(std::make_shared<ThrowingDetector>());
  auto r = detector.Detect({"keys"}, 1.0, Soon());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInternal);
  EXPECT_NE(r.status().message().find("camera unplugged"), std::string::npos);
}

}  // namespace
}  // namespace seekd::hw
