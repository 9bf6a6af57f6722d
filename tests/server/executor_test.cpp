// The search executor and its event log without gRPC in between, on the simulator and a real
// SQLite file: watchers on other threads, cancels, shutdowns and a database that cannot grow.
// scripts/sanitize.sh runs these under ThreadSanitizer (gRPC itself, built without TSan,
// cannot be checked that way).
#include "seekd/server/executor.hpp"

#include <google/protobuf/util/time_util.h>
#include <gtest/gtest.h>

#include <set>
#include <thread>

#include "arena_robot.hpp"
#include "seekd/maps/geojson.hpp"
#include "seekd/server/object_models.hpp"
#include "seekd/storage/repositories.hpp"
#include "test_support.hpp"

namespace seekd::server {
namespace {

using seekd::testing::ReadFile;
using seekd::testing::ReferenceData;

// A watcher as WatchSearch is one: stored events after the last seen, then wait.
struct Watcher {
  std::vector<v1::SearchEvent> events;
  std::optional<Status> halted;

  void Follow(EventLog& log, const std::string& id) {
    std::int64_t last = 0;
    for (int rounds = 0; rounds < 20000; ++rounds) {
      auto batch = log.After(id, last, 64);
      ASSERT_TRUE(batch.ok()) << batch.status().ToString();
      for (const auto& e : *batch) {
        events.push_back(e);
        last = e.sequence();
        if (e.kind() == v1::SearchEvent::FINISHED) return;
      }
      if (batch->empty()) {
        if ((halted = log.Halted(id))) return;
        log.WaitForNewer(id, last, std::chrono::milliseconds(50));
      }
    }
    FAIL() << "the search did not end";
  }
};

class ExecutorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(Open(0));
    const std::string yaml_text = ReadFile(ReferenceData("arena.yaml"));
    const std::string image = ReadFile(ReferenceData("arena.pgm"));
    auto yaml = maps::ParseMapYaml(yaml_text).value();
    auto grid = maps::DecodeMapImage(yaml, image).value();
    auto specs =
        maps::ParseLocationsGeoJson(ReadFile(ReferenceData("arena.geojson")), &grid.info()).value();
    auto map = storage::MapRepository(*db).Create({"arena", yaml_text, image, yaml, grid});
    ASSERT_TRUE(map.ok()) << map.status().ToString();
    ASSERT_TRUE(storage::LocationRepository(*db).Import(map->id, specs, false).ok());
  }

  void TearDown() override { Close(); }

  void Open(std::int64_t max_bytes) {
    auto opened =
        storage::Database::Open(dir.path() / "seekd.db", storage::SeekdMigrations(), max_bytes);
    ASSERT_TRUE(opened.ok()) << opened.status().ToString();
    db = std::move(opened).value();
    models = std::make_unique<ObjectModels>(*db);
    robots = std::make_unique<RobotRegistry>(*db, *models);
    RobotConfig robot = seekd::testing::ArenaSimRobot();
    robot.sim.time_scale = time_scale;
    robot.pose_updates_hz = pose_updates_hz;
    ASSERT_TRUE(robots->AddConfigured(robot).ok());
    robot.id = "sim-2";  // for the searches on two robots
    robot.start = Pose2D{2.5, 4.5, 0};
    ASSERT_TRUE(robots->AddConfigured(robot).ok());
    log = std::make_unique<EventLog>(*db);
    executor = std::make_unique<SearchExecutor>(*db, costmaps, *robots, *log);
  }

  void Close() {
    executor.reset();
    log.reset();
    robots.reset();
    models.reset();
    db.reset();
  }

  std::string Start() {
    StartRequest request;
    request.plan.map = "arena";
    request.plan.targets = {"glasses", "keys"};
    request.robot = "sim-1";
    request.has_start = true;  // each search from the same pose
    request.plan.start = {8.5, 6.5};
    request.start_yaw = 3.14159;
    auto search = executor->Start(request);
    EXPECT_TRUE(search.ok()) << search.status().ToString();
    return search.ok() ? search->id : "";
  }

  // Follows a search with `n` watchers on their own threads while `meanwhile` runs.
  std::vector<Watcher> WatchWith(const std::string& id, int n,
                                 const std::function<void()>& meanwhile = {}) {
    std::vector<Watcher> watchers(n);
    std::vector<std::thread> threads;
    for (auto& w : watchers) threads.emplace_back([&, id] { w.Follow(*log, id); });
    if (meanwhile) meanwhile();
    for (auto& t : threads) t.join();
    return watchers;
  }

  static void ExpectSameAndContiguous(const std::vector<Watcher>& watchers) {
    for (const auto& w : watchers) {
      ASSERT_EQ(w.events.size(), watchers[0].events.size());
      for (size_t i = 0; i < w.events.size(); ++i) {
        EXPECT_EQ(w.events[i].sequence(), static_cast<std::int64_t>(i + 1));
        EXPECT_EQ(w.events[i].kind(), watchers[0].events[i].kind());
      }
    }
  }

  double time_scale = 0;  // as fast as the machine goes
  double pose_updates_hz = 2;
  seekd::testing::TempDir dir;
  std::unique_ptr<storage::Database> db;
  CostmapCache costmaps;
  std::unique_ptr<ObjectModels> models;
  std::unique_ptr<RobotRegistry> robots;
  std::unique_ptr<EventLog> log;
  std::unique_ptr<SearchExecutor> executor;
};

TEST_F(ExecutorTest, ConcurrentWatchersSeeEverySearchEventOnceInOrder) {
  for (int round = 0; round < 3; ++round) {
    const std::string id = Start();
    const auto watchers = WatchWith(id, 4);
    ExpectSameAndContiguous(watchers);
    ASSERT_FALSE(watchers[0].events.empty());
    EXPECT_EQ(watchers[0].events.back().state(), v1::SUCCEEDED);
  }
}

TEST_F(ExecutorTest, ACancelFromAnotherThreadEndsTheSearchForEveryWatcher) {
  Close();
  time_scale = 20;  // paced, so the cancel lands mid-search
  ASSERT_NO_FATAL_FAILURE(Open(0));
  const std::string id = Start();
  const auto watchers = WatchWith(id, 3, [&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    EXPECT_TRUE(executor->Cancel(id).ok());
  });
  ExpectSameAndContiguous(watchers);
  EXPECT_EQ(watchers[0].events.back().state(), v1::CANCELLED);
}

// One search on two robots, each on its own thread and sharing the crew (the case TSan runs for
// it): every watcher sees the same events once, both robots search, and a cancel from another
// thread stops both and frees them.
TEST_F(ExecutorTest, TwoRobotsShareOneSearchAndACancelStopsBoth) {
  StartRequest request;
  request.plan.map = "arena";
  request.plan.targets = {"glasses", "keys"};
  request.plan.cost = planner::CostFunction::kExpectedTime;
  request.robots = {"sim-1", "sim-2"};
  request.starts = {{8.5, 6.5, 3.14159}, {2.5, 4.5, 0}};
  auto search = executor->Start(request);
  ASSERT_TRUE(search.ok()) << search.status().ToString();
  const auto watchers = WatchWith(search->id, 3);
  ExpectSameAndContiguous(watchers);
  std::set<std::string> arrived;
  for (const auto& e : watchers[0].events)
    if (e.kind() == v1::SearchEvent::ARRIVED) arrived.insert(e.robot());
  EXPECT_EQ(arrived, (std::set<std::string>{"sim-1", "sim-2"}));
  EXPECT_EQ(watchers[0].events.back().state(), v1::SUCCEEDED)
      << watchers[0].events.back().message();

  Close();
  time_scale = 20;  // paced, so the cancel lands mid-search
  ASSERT_NO_FATAL_FAILURE(Open(0));
  search = executor->Start(request);
  ASSERT_TRUE(search.ok()) << search.status().ToString();
  const auto cancelled = WatchWith(search->id, 2, [&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    EXPECT_TRUE(executor->Cancel(search->id).ok());
  });
  ExpectSameAndContiguous(cancelled);
  EXPECT_EQ(cancelled[0].events.back().state(), v1::CANCELLED);
  for (const auto* id : {"sim-1", "sim-2"}) EXPECT_EQ(robots->Get(id)->current_search, "") << id;
}

TEST_F(ExecutorTest, AShutdownInterruptsARunningSearchForEveryWatcher) {
  Close();
  time_scale = 20;
  ASSERT_NO_FATAL_FAILURE(Open(0));
  const std::string id = Start();
  const auto watchers = WatchWith(id, 3, [&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    executor->Shutdown();
  });
  ExpectSameAndContiguous(watchers);
  EXPECT_EQ(watchers[0].events.back().state(), v1::INTERRUPTED);
}

// A paced robot reports where it is while it drives: POSE events only between a NAVIGATING
// and what ends that navigation, for its location, at most pose_updates_hz a second, each
// where the robot has moved to.
TEST_F(ExecutorTest, ADrivingRobotReportsItsPoseAtABoundedRate) {
  Close();
  time_scale = 80;
  pose_updates_hz = 10;
  ASSERT_NO_FATAL_FAILURE(Open(0));
  const auto events = WatchWith(Start(), 1)[0].events;
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().state(), v1::SUCCEEDED);
  using google::protobuf::util::TimeUtil;
  std::string driving_to;  // the location of the navigation under way
  const v1::SearchEvent* last_pose = nullptr;
  int poses = 0;
  for (const auto& e : events) {
    if (e.kind() == v1::SearchEvent::NAVIGATING) driving_to = e.location_name();
    if (e.kind() == v1::SearchEvent::ARRIVED || e.kind() == v1::SearchEvent::LOOKED) {
      driving_to.clear();
      last_pose = nullptr;
    }
    if (e.kind() != v1::SearchEvent::POSE) continue;
    ++poses;
    EXPECT_FALSE(driving_to.empty()) << "POSE #" << e.sequence() << " outside a navigation";
    EXPECT_EQ(e.location_name(), driving_to);
    if (last_pose != nullptr) {
      EXPECT_GE(TimeUtil::DurationToMilliseconds(e.time() - last_pose->time()), 90);
      const double moved = std::hypot(e.robot_pose().x() - last_pose->robot_pose().x(),
                                      e.robot_pose().y() - last_pose->robot_pose().y());
      EXPECT_GE(moved, 0.02);
    }
    last_pose = &e;
  }
  EXPECT_GE(poses, 3);
}

TEST_F(ExecutorTest, ASearchThatCannotStoreEventsHaltsItsWatchers) {
  const auto path = dir.path() / "seekd.db";
  Close();  // checkpoints the WAL into the file
  ASSERT_NO_FATAL_FAILURE(
      Open(static_cast<std::int64_t>(std::filesystem::file_size(path)) + 3 * 4096));
  const std::string id = Start();
  const auto watchers = WatchWith(id, 3);
  for (const auto& w : watchers) {
    ASSERT_TRUE(w.halted.has_value());
    EXPECT_EQ(w.halted->code(), StatusCode::kUnavailable);
    EXPECT_NE(w.halted->message().find("disk full"), std::string::npos) << w.halted->message();
  }
}

}  // namespace
}  // namespace seekd::server

namespace seekd::server {
namespace {

TEST_F(ExecutorTest, ManyMoreSearchesThanFeedsKeptAreServedFromMemoryOrStorage) {
  const auto map_id = storage::MapRepository(*db).Get("arena")->id;
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < EventLog::kIdleFeeds + 20; ++i) {
    auto search = storage::SearchRepository(*db).Create(
        {map_id, "sim-1", {"keys"}, "step-by-step", "normal", "{}", ""});
    ASSERT_TRUE(search.ok());
    ids.push_back(search->id);
    for (int k = 0; k < 3; ++k) {
      v1::SearchEvent e;
      e.set_kind(k == 2 ? v1::SearchEvent::FINISHED : v1::SearchEvent::NOTE);
      ASSERT_TRUE(log->Append(search->id, e).ok());
    }
  }
  // The oldest feeds were dropped: their events come from SQLite, the same as from memory.
  for (const auto& id : ids) {
    auto batch = log->Next(id, 1, 10);
    ASSERT_TRUE(batch.ok()) << batch.status().ToString();
    ASSERT_EQ(batch->events.size(), 2u) << id;
    EXPECT_EQ(batch->events[0]->sequence(), 2);
    EXPECT_EQ(batch->events[1]->kind(), v1::SearchEvent::FINISHED);
    EXPECT_EQ(batch->events[1]->search_id(), id);
  }
}

}  // namespace
}  // namespace seekd::server
