// Searches of furniture with levels, end to end without gRPC: the reference arena in a real
// SQLite file, its bar made a shelving unit (shelves at 0.3 and 0.7 m under its top at 1.1 m),
// and the simulator seeing an object on a level only where the camera model says it can.
#include <gtest/gtest.h>

#include <thread>

#include "arena_robot.hpp"
#include "seekd/maps/geojson.hpp"
#include "seekd/maps/visibility.hpp"
#include "seekd/server/executor.hpp"
#include "seekd/server/object_models.hpp"
#include "seekd/storage/repositories.hpp"
#include "test_support.hpp"

namespace seekd::server {
namespace {

using seekd::testing::ReadFile;
using seekd::testing::ReferenceData;

std::vector<v1::SearchEvent> FollowToTheEnd(EventLog& log, const std::string& id) {
  std::vector<v1::SearchEvent> events;
  std::int64_t last = 0;
  for (int rounds = 0; rounds < 20000; ++rounds) {
    auto batch = log.After(id, last, 64);
    if (!batch.ok()) break;
    for (const auto& e : *batch) {
      events.push_back(e);
      last = e.sequence();
      if (e.kind() == v1::SearchEvent::FINISHED) return events;
    }
    if (batch->empty()) log.WaitForNewer(id, last, std::chrono::milliseconds(50));
  }
  ADD_FAILURE() << "the search did not end";
  return events;
}

class LevelsSearchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto opened = storage::Database::Open(dir.path() / "seekd.db", storage::SeekdMigrations(), 0);
    ASSERT_TRUE(opened.ok()) << opened.status().ToString();
    db = std::move(opened).value();
    const std::string yaml_text = ReadFile(ReferenceData("arena.yaml"));
    const std::string image = ReadFile(ReferenceData("arena.pgm"));
    auto yaml = maps::ParseMapYaml(yaml_text).value();
    auto grid = maps::DecodeMapImage(yaml, image).value();
    auto specs =
        maps::ParseLocationsGeoJson(ReadFile(ReferenceData("arena.geojson")), &grid.info()).value();
    for (auto& spec : specs) {
      if (spec.name == "bar")
        spec.levels = {{0.3, {}, {}, {}}, {0.7, {}, {}, {}}, {1.1, {}, {}, {}}};
      if (spec.name == "bar") bar = spec;
    }
    auto map = storage::MapRepository(*db).Create({"arena", yaml_text, image, yaml, grid});
    ASSERT_TRUE(map.ok()) << map.status().ToString();
    ASSERT_TRUE(storage::LocationRepository(*db).Import(map->id, specs, false).ok());
    models = std::make_unique<ObjectModels>(*db);
    robots = std::make_unique<RobotRegistry>(*db, *models);
    log = std::make_unique<EventLog>(*db);
    executor = std::make_unique<SearchExecutor>(*db, costmaps, *robots, *log);
  }

  void TearDown() override {
    executor.reset();
    log.reset();
    robots.reset();
  }

  // A robot with its camera 1.4 m up, pitched down between `pitch_min` and `pitch_max`, with
  // the keys on the bar's top, 0.3 m in from its front edge.
  void AddRobot(const std::string& id, double pitch_min, double pitch_max, bool keys = true) {
    RobotConfig robot = TiltingRobot(id, pitch_min, pitch_max);
    if (keys) robot.objects = {{"keys", {7.7, 3.3}, 1.1}};
    ASSERT_TRUE(robots->AddConfigured(robot).ok());
  }

  static RobotConfig TiltingRobot(const std::string& id, double pitch_min, double pitch_max) {
    RobotConfig robot = seekd::testing::ArenaSimRobot();
    robot.id = id;
    robot.sim.camera_height_m = 1.4;
    robot.sim.camera_pitch_min_rad = pitch_min;
    robot.sim.camera_pitch_max_rad = pitch_max;
    robot.objects.clear();
    return robot;
  }

  std::vector<v1::SearchEvent> Search(const std::string& robot, double level_seen_share = 0.9) {
    StartRequest request;
    request.strategy_options.level_seen_share = level_seen_share;
    request.plan.map = "arena";
    request.plan.targets = {"keys"};
    request.robot = robot;
    request.has_start = true;
    request.plan.start = {8.5, 6.5};
    request.start_yaw = 3.14159;
    auto search = executor->Start(request);
    EXPECT_TRUE(search.ok()) << search.status().ToString();
    return search.ok() ? FollowToTheEnd(*log, search->id) : std::vector<v1::SearchEvent>{};
  }

  seekd::testing::TempDir dir;
  std::unique_ptr<storage::Database> db;
  maps::LocationSpec bar;
  CostmapCache costmaps;
  std::unique_ptr<ObjectModels> models;
  std::unique_ptr<RobotRegistry> robots;
  std::unique_ptr<EventLog> log;
  std::unique_ptr<SearchExecutor> executor;
};

const v1::Detection* Accepted(const std::vector<v1::SearchEvent>& events) {
  for (const auto& e : events) {
    for (const auto& d : e.detections()) {
      if (d.accepted()) return &d;
    }
  }
  return nullptr;
}

// The keys lie 0.3 m into the top of the bar, 1.1 m up: from the robot's 1.4 m camera they are
// 0.3 m below the eye and about 0.85 m away, 19 degrees down. A camera fixed at 52 degrees
// (its view 28 to 75 degrees down) never sees them; a head that tilts finds them, on the top.
TEST_F(LevelsSearchTest, AnObjectOnTheTopShelfIsFoundOnlyByTilting) {
  ASSERT_NO_FATAL_FAILURE(AddRobot("fixed", 0.9, 0.9));
  ASSERT_NO_FATAL_FAILURE(AddRobot("tilting", 0.0, 0.9));

  const auto fixed = Search("fixed");
  ASSERT_FALSE(fixed.empty());
  EXPECT_EQ(Accepted(fixed), nullptr);
  EXPECT_NE(fixed.back().state(), v1::SUCCEEDED);

  const auto tilting = Search("tilting");
  ASSERT_FALSE(tilting.empty());

  EXPECT_EQ(tilting.back().state(), v1::SUCCEEDED);
  const v1::Detection* keys = Accepted(tilting);
  ASSERT_NE(keys, nullptr);
  EXPECT_EQ(keys->level(), "top");
  // The looks at the bar say where the camera was pointed and what each level has had seen.
  bool told = false;
  for (const auto& e : tilting) {
    if (e.location_name() == "bar" && e.kind() == v1::SearchEvent::DETECTION) {
      told = e.message().find("seen so far: top") != std::string::npos;
    }
  }
  EXPECT_TRUE(told);
}

// Recognition in the rendered camera, level by level: the keys stand on the bar's middle shelf
// (0.7 m, under its top at 1.1 m), 0.15 m in from the front. The frames are rendered from the
// head at the pitch the search commanded, the keys drawn on their shelf; the detector places
// them on the shelf the ray to their foot meets, so the sighting names it.
TEST_F(LevelsSearchTest, TheRenderedCameraFindsAnObjectOnTheMiddleShelf) {
  int features = 0;
  ASSERT_TRUE(
      models->Add("keys", ReadFile(ReferenceData("images/objects/keys.jpg")), &features).ok());
  RobotConfig robot = TiltingRobot("seeing", 0.0, 0.9);
  robot.detector = "opencv";
  robot.objects = {{"keys", {7.7, 3.45}, 0.7}};
  ASSERT_TRUE(robots->AddConfigured(robot).ok());

  const auto events = Search("seeing");
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().state(), v1::SUCCEEDED);
  const v1::Detection* keys = Accepted(events);
  ASSERT_NE(keys, nullptr);
  EXPECT_EQ(keys->level(), "middle shelf");
  EXPECT_NEAR(keys->position().x(), 7.7, 0.15);
  EXPECT_NEAR(keys->position().y(), 3.45, 0.15);
}

const v1::SearchEvent* BarDone(const std::vector<v1::SearchEvent>& events) {
  const v1::SearchEvent* done = nullptr;
  for (const auto& e : events) {
    if (e.kind() == v1::SearchEvent::LOCATION_DONE && e.location_name() == "bar") done = &e;
  }
  return done;
}

// The share of the bottom shelf said seen in LOCATION_DONE's "levels seen: bottom shelf (0.30 m)
// 89 %, ..."; -1 when it says none.
int BottomShare(const v1::SearchEvent& done) {
  const std::string words = "levels seen: bottom shelf (0.30 m) ";
  const auto at = done.message().find(words);
  return at == std::string::npos ? -1 : std::stoi(done.message().substr(at + words.size()));
}

// Close up, the shelf at 0.3 m under the one at 0.7 m is seen only at its front from 1.4 m up
// (0.4 / 0.7 of the camera's 0.55 m from it: 0.31 m of its 0.6 m); standing back from the bar
// (about 1 m from its front: 0.6 * 0.7 / 0.4) the camera sees to its back, and of the bar's 1.8 m
// width as much as its stops (two, the costmap blocking the way round) take in: more than 80 %.
// Counted searched at 80 %, the bar is searched and the search exhausted.
TEST_F(LevelsSearchTest, StandingBackTheRobotSeesTheBottomShelfToItsBack) {
  ASSERT_NO_FATAL_FAILURE(AddRobot("tilting", 0.0, 0.9, /*keys=*/false));
  const auto events = Search("tilting", 0.8);
  ASSERT_FALSE(events.empty());
  const v1::SearchEvent* done = BarDone(events);
  ASSERT_NE(done, nullptr);
  EXPECT_GT(BottomShare(*done), 80) << done->message();
  EXPECT_EQ(events.back().state(), v1::EXHAUSTED);
  EXPECT_EQ(events.back().unsearched_size(), 0);
}

// A location with levels counts as searched only once each level is seen enough. The bar's
// bottom level made a cubby 15 cm high (0.3 m, under a shelf at 0.45 m): from 1.4 m up the camera
// sees 0.15 / 0.95 of its distance into it, so even as far back as its range allows it sees only
// the front. The bar is searched in part, retried, and named in the outcome with each level's
// share.
TEST_F(LevelsSearchTest, ABarWhoseCubbyIsHiddenIsSearchedInPart) {
  bar.levels = {{0.3, {}, {}, {}}, {0.45, {}, {}, {}}, {1.1, {}, {}, {}}};
  auto stored = storage::LocationRepository(*db).ListAll("map-1");
  ASSERT_TRUE(stored.ok());
  for (const auto& l : *stored) {
    if (l.spec.name != "bar") continue;
    ASSERT_TRUE(storage::LocationRepository(*db).Update(l.id, bar).ok());
  }
  ASSERT_NO_FATAL_FAILURE(AddRobot("tilting", 0.0, 0.9, /*keys=*/false));
  const auto events = Search("tilting");
  ASSERT_FALSE(events.empty());
  const v1::SearchEvent* done = BarDone(events);
  ASSERT_NE(done, nullptr);
  EXPECT_NE(done->message().find("levels seen: bottom shelf (0.30 m)"), std::string::npos)
      << done->message();
  const v1::SearchEvent& finished = events.back();
  EXPECT_EQ(finished.state(), v1::INCOMPLETE);
  ASSERT_EQ(finished.unsearched_size(), 1);
  EXPECT_EQ(finished.unsearched(0).location_name(), "bar");
  EXPECT_NE(finished.unsearched(0).reason().find("a level is seen less than 90 %"),
            std::string::npos)
      << finished.unsearched(0).reason();
}

// From where the robot stood when it arrived at the bar, every level is in view at some pitch:
// the viewpoints kept for a location with levels are those that see its worst level best.
TEST_F(LevelsSearchTest, TheViewpointChosenForTheBarSeesEveryLevel) {
  ASSERT_NO_FATAL_FAILURE(AddRobot("tilting", 0.0, 0.9));
  const auto events = Search("tilting");
  maps::CameraModel camera;
  camera.mount_height_m = 1.4;
  camera.pitch_min_rad = 0.0;
  camera.pitch_max_rad = 0.9;
  camera.horizontal_fov_rad = 1.05;
  camera.range_m = 2.5;
  const maps::LevelStack levels = maps::LevelsOf(bar);
  const Eigen::Vector2d centre = maps::Centroid(bar.polygon);
  int arrivals = 0;
  for (const auto& e : events) {
    if (e.kind() != v1::SearchEvent::ARRIVED || e.location_name() != "bar") continue;
    ++arrivals;
    const Pose2D at{e.robot_pose().x(), e.robot_pose().y(),
                    std::atan2(centre.y() - e.robot_pose().y(), centre.x() - e.robot_pose().x())};
    for (size_t i = 0; i < levels.size(); ++i) {
      EXPECT_GT(maps::BestLook(camera, at, levels, i).share, 0) << "level " << i;
    }
  }
  EXPECT_GE(arrivals, 1);
}

}  // namespace
}  // namespace seekd::server
