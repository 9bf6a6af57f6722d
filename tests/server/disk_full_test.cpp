// A database that cannot grow during a search. The size cap (`db_max_mb`) fails writes exactly
// as a full disk does (SQLITE_FULL); tests/faults/fault_test.py does the same on a real full file
// system. And a store that fails for another reason, which must say so.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <filesystem>

#include "arena_robot.hpp"
#include "seekd/v1/robots.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"
#include "server_fixture.hpp"

namespace seekd::testing {
namespace {

struct DiskFullTest : ServerTest {
  void ConfigureOptions(server::ServerOptions& options) override {
    options.db_max_bytes = cap_bytes;
    options.add_robots = [](server::RobotRegistry& registry) {
      return registry.AddConfigured(ArenaSimRobot());
    };
  }

  // Restarts the server with room for only a few more pages than the database has now.
  void RestartNearlyFull() {
    StopServer();  // closing the last connection checkpoints the WAL into the file
    cap_bytes =
        static_cast<std::int64_t>(std::filesystem::file_size(dir.path() / "seekd.db")) + 3 * 4096;
    Restart();
  }

  void Restart() {
    StartServer();
    search = v1::SearchService::NewStub(channel);
    robots = v1::RobotService::NewStub(channel);
  }

  v1::StartSearchRequest Start() {
    v1::StartSearchRequest r;
    r.set_map("arena");
    r.add_targets("glasses");
    r.add_targets("keys");
    r.set_robot("sim-1");
    r.set_strategy(v1::STEP_BY_STEP);
    return r;
  }

  // Reads the stream to its end: the events and the final status.
  grpc::Status Watch(const std::string& id, std::vector<v1::SearchEvent>& events) {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    v1::WatchSearchRequest watch;
    watch.set_id(id);
    auto reader = search->WatchSearch(&ctx, watch);
    for (v1::SearchEvent e; reader->Read(&e);) events.push_back(e);
    return reader->Finish();
  }

  v1::Robot Robot() {
    v1::GetRobotRequest get;
    get.set_id("sim-1");
    v1::Robot robot;
    EXPECT_TRUE(robots->GetRobot(Ctx().get(), get, &robot).ok());
    return robot;
  }

  std::int64_t cap_bytes = 0;
  std::unique_ptr<v1::SearchService::Stub> search;
  std::unique_ptr<v1::RobotService::Stub> robots;
};

TEST_F(DiskFullTest, ASearchThatCannotStoreItsEventsStopsAndEndsItsWatchers) {
  ImportArena();
  RestartNearlyFull();
  v1::Search started;
  ASSERT_TRUE(search->StartSearch(Ctx().get(), Start(), &started).ok());

  std::vector<v1::SearchEvent> events;
  const grpc::Status ended = Watch(started.id(), events);
  EXPECT_EQ(ended.error_code(), grpc::StatusCode::UNAVAILABLE) << ended.error_message();
  EXPECT_NE(ended.error_message().find("disk full"), std::string::npos) << ended.error_message();
  ASSERT_FALSE(events.empty());
  EXPECT_NE(events.back().kind(), v1::SearchEvent::FINISHED);

  // The robot was stopped where the last stored event left it, and stays there.
  const v1::Robot first = Robot();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const v1::Robot later = Robot();
  EXPECT_DOUBLE_EQ(first.pose().x(), later.pose().x());
  EXPECT_DOUBLE_EQ(first.pose().y(), later.pose().y());

  // Writes that do not fit are refused by name, not as INTERNAL, and store nothing.
  v1::Map copy;
  const grpc::Status refused = maps->ImportMap(Ctx().get(), ArenaImport("arena 2"), &copy);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refused.error_message();
  EXPECT_NE(refused.error_message().find("disk full"), std::string::npos);
  v1::ListMapsResponse listed;
  ASSERT_TRUE(maps->ListMaps(Ctx().get(), {}, &listed).ok());
  EXPECT_EQ(listed.maps_size(), 1);

  // With space again (a restart without the cap), the search ends INTERRUPTED with every event
  // a watcher was sent, and the robot takes a new search.
  StopServer();
  cap_bytes = 0;
  Restart();
  std::vector<v1::SearchEvent> stored;
  ASSERT_TRUE(Watch(started.id(), stored).ok());
  ASSERT_EQ(stored.size(), events.size() + 1);
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(stored[i].sequence(), static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(stored[i].kind(), events[i].kind());
  }
  EXPECT_EQ(stored.back().state(), v1::INTERRUPTED);
  v1::Search next;
  const grpc::Status again = search->StartSearch(Ctx().get(), Start(), &next);
  ASSERT_TRUE(again.ok()) << again.error_message();
  std::vector<v1::SearchEvent> run;
  ASSERT_TRUE(Watch(next.id(), run).ok());
  EXPECT_EQ(run.back().state(), v1::SUCCEEDED);
}

// A write refused for a reason other than space (here a trigger that another connection put on
// the sightings table) is not called a full disk; the search's found list does not name what
// could not be stored, so GetSearch and the memory agree.
TEST_F(DiskFullTest, AStoreFailureThatIsNotAFullDiskSaysWhatItIs) {
  ImportArena();
  search = v1::SearchService::NewStub(channel);
  sqlite3* side = nullptr;
  ASSERT_EQ(sqlite3_open((dir.path() / "seekd.db").c_str(), &side), SQLITE_OK);
  char* error = nullptr;
  ASSERT_EQ(sqlite3_exec(side,
                         "CREATE TRIGGER refuse BEFORE INSERT ON sightings BEGIN "
                         "SELECT RAISE(ABORT, 'the sightings table refuses rows'); END;",
                         nullptr, nullptr, &error),
            SQLITE_OK)
      << (error ? error : "");
  sqlite3_close(side);

  v1::Search started;
  ASSERT_TRUE(search->StartSearch(Ctx().get(), Start(), &started).ok());
  std::vector<v1::SearchEvent> events;
  const grpc::Status ended = Watch(started.id(), events);
  EXPECT_EQ(ended.error_code(), grpc::StatusCode::INTERNAL) << ended.error_message();
  EXPECT_NE(ended.error_message().find("a detection could not be stored"), std::string::npos)
      << ended.error_message();
  EXPECT_NE(ended.error_message().find("refuses rows"), std::string::npos);
  EXPECT_EQ(ended.error_message().find("space"), std::string::npos) << ended.error_message();

  v1::GetSearchRequest get;
  get.set_id(started.id());
  v1::Search search_now;
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(search->GetSearch(Ctx().get(), get, &search_now).ok());
    if (search_now.state() == v1::FAILED) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(search_now.state(), v1::FAILED) << search_now.message();
  EXPECT_EQ(search_now.found_size(), 0) << search_now.found(0);
}

}  // namespace
}  // namespace seekd::testing
