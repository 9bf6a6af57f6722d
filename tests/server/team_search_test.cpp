// One search on two robots over gRPC, with mock adapters at the hardware boundary: the robots
// split the arena's locations and search each once, a find by one ends the other's work, a robot
// that gets stuck hands its locations to the other, a cancel stops both, and a start that names
// a robot twice, an unknown or a busy one starts nothing.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <thread>

#include "mock_robot.hpp"
#include "seekd/v1/robots.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"
#include "server_fixture.hpp"
#include "watch_events.hpp"

namespace seekd::testing {
namespace {

using namespace std::chrono_literals;

const Status kBlocked(StatusCode::kAborted, "blocked by a chair");

struct Mock {
  std::shared_ptr<hw::MockRobot> robot;
  std::shared_ptr<hw::MockDetector> detector;
};

struct TeamSearchTest : ServerTest {
  void SetUp() override {
    for (const auto& [id, start] :
         {std::pair{"mock-1", Pose2D{8.5, 6.5, 0}}, std::pair{"mock-2", Pose2D{2.5, 4.5, 0}}}) {
      Mock m{std::make_shared<hw::MockRobot>(start), std::make_shared<hw::MockDetector>()};
      // The glasses lie on the side table; each mock sees them from within 1.5 m.
      m.detector->PlaceObject(m.robot, "glasses", {0.55, 3.65}, 1.5);
      mocks[id] = m;
    }
    ServerTest::SetUp();
    search = v1::SearchService::NewStub(channel);
    robots = v1::RobotService::NewStub(channel);
    ImportArena();
  }

  void ConfigureOptions(server::ServerOptions& options) override {
    options.add_robots = [this](server::RobotRegistry& registry) {
      for (const auto& [id, m] : mocks) {
        SEEKD_RETURN_IF_ERROR(registry.AddReady(id, "mock", m.robot, m.detector,
                                                std::make_shared<SteadyClock>(), 5, 0.0));
      }
      return Status::Ok();
    };
  }

  static v1::StartSearchRequest Request(v1::CostFunction cost = v1::EXPECTED_TIME) {
    v1::StartSearchRequest r;
    r.set_map("arena");
    r.add_targets("glasses");
    r.add_targets("keys");  // nowhere: every location is searched
    r.add_robots("mock-1");
    r.add_robots("mock-2");
    r.set_cost_function(cost);
    return r;
  }

  grpc::Status Start(const v1::StartSearchRequest& request, v1::Search* started) {
    return search->StartSearch(Ctx().get(), request, started);
  }

  std::vector<v1::SearchEvent> Watch(const std::string& id) {
    grpc::Status ended;
    auto events = WatchEvents(*search, id, 0, 1000000, &ended);
    EXPECT_TRUE(ended.ok()) << ended.error_message();
    return events;
  }

  std::string CurrentSearch(const std::string& robot) {
    v1::GetRobotRequest r;
    r.set_id(robot);
    v1::Robot out;
    EXPECT_TRUE(robots->GetRobot(Ctx().get(), r, &out).ok());
    return out.current_search();
  }

  int Searches() {
    v1::ListSearchesResponse out;
    EXPECT_TRUE(search->ListSearches(Ctx().get(), {}, &out).ok());
    return out.searches_size();
  }

  // Location name -> the robots that searched it through (LOCATION_DONE without a reason).
  static std::map<std::string, std::vector<std::string>> SearchedBy(
      const std::vector<v1::SearchEvent>& events) {
    std::map<std::string, std::vector<std::string>> out;
    for (const auto& e : events) {
      if (e.kind() == v1::SearchEvent::LOCATION_DONE &&
          e.message().find("not reached") == std::string::npos) {
        out[e.location_name()].push_back(e.robot());
      }
    }
    return out;
  }

  static std::set<std::string> Robots(const std::vector<v1::SearchEvent>& events,
                                      v1::SearchEvent::Kind kind) {
    std::set<std::string> out;
    for (const auto& e : events)
      if (e.kind() == kind) out.insert(e.robot());
    return out;
  }

  // A 10 m x 8 m home: the hall where the robots stand, and south of a wall (y in [2.9, 3.1])
  // a room with two tables, reached through one doorway 0.8 m wide (x in [4.6, 5.4]), where two
  // robots cannot pass each other.
  void ImportDoorwayHome() {
    constexpr int kW = 200, kH = 160;  // 0.05 m cells
    std::string pgm = "P5\n" + std::to_string(kW) + " " + std::to_string(kH) + "\n255\n";
    for (int row = 0; row < kH; ++row) {  // the image's first row is the map's north edge
      const double y = (kH - row - 0.5) * 0.05;
      for (int col = 0; col < kW; ++col) {
        const double x = (col + 0.5) * 0.05;
        const bool border = col == 0 || row == 0 || col == kW - 1 || row == kH - 1;
        const bool wall = y > 2.9 && y < 3.1 && !(x > 4.6 && x < 5.4);
        pgm.push_back(static_cast<char>(border || wall ? 0 : 254));
      }
    }
    v1::ImportMapRequest map;
    map.set_name("doorway");
    map.set_yaml(
        "image: doorway.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n");
    map.set_image_data(pgm);
    v1::Map imported;
    auto status = maps->ImportMap(Ctx().get(), map, &imported);
    ASSERT_TRUE(status.ok()) << status.error_message();
    std::string features;
    for (const auto& [name, x] : {std::pair{"west table", 3.0}, std::pair{"east table", 7.0}}) {
      features += fmt::format(
          R"({}{{"type": "Feature", "properties": {{"name": "{}", "priors": {{"keys": "likely"}}}},
              "geometry": {{"type": "Polygon", "coordinates": [[[{}, 1.0], [{}, 1.0],
              [{}, 1.4], [{}, 1.4], [{}, 1.0]]]}}}})",
          features.empty() ? "" : ",", name, x - 0.2, x + 0.2, x + 0.2, x - 0.2, x - 0.2);
    }
    v1::ImportLocationsRequest request;
    request.set_map("doorway");
    request.set_geojson(R"({"type": "FeatureCollection", "features": [)" + features + "]}");
    v1::ImportLocationsResponse response;
    status = locations->ImportLocations(Ctx().get(), request, &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }

  std::map<std::string, Mock> mocks;
  std::unique_ptr<v1::SearchService::Stub> search;
  std::unique_ptr<v1::RobotService::Stub> robots;
};

// Every location searched once, between both robots, by either cost function.
TEST_F(TeamSearchTest, TwoRobotsSplitTheLocationsAndSearchEachOnce) {
  for (const auto cost : {v1::EXPECTED_TIME, v1::NORMAL}) {
    v1::Search started;
    const auto status = Start(Request(cost), &started);
    ASSERT_TRUE(status.ok()) << status.error_message();
    EXPECT_EQ(started.robot_id(), "mock-1");
    ASSERT_EQ(started.robots_size(), 2);
    EXPECT_EQ(started.robots(1), "mock-2");
    const auto events = Watch(started.id());
    ASSERT_FALSE(events.empty());
    const auto& last = events.back();
    EXPECT_EQ(last.kind(), v1::SearchEvent::FINISHED);
    EXPECT_EQ(last.state(), v1::EXHAUSTED) << last.message();
    EXPECT_EQ(last.robot(), "");  // the search's own event
    EXPECT_EQ(last.found_size(), 1);
    // The paper's cost searches every location; by expected time the bed (no keys there) is
    // ruled out once the glasses are found.
    const auto searched = SearchedBy(events);
    EXPECT_EQ(searched.size(), cost == v1::NORMAL ? 5u : 4u);
    for (const auto& [location, by] : searched) EXPECT_EQ(by.size(), 1u) << location;
    EXPECT_EQ(last.unsearched_size(), 0);
    EXPECT_EQ(Robots(events, v1::SearchEvent::ARRIVED), (std::set<std::string>{"mock-1", "mock-2"}))
        << "cost function " << cost;
    EXPECT_EQ(Robots(events, v1::SearchEvent::PLAN_MADE),
              (std::set<std::string>{"mock-1", "mock-2"}));
    EXPECT_EQ(events.front().kind(), v1::SearchEvent::STATE_CHANGED);
    EXPECT_EQ(events.front().state(), v1::PLANNING);
    EXPECT_EQ(CurrentSearch("mock-1"), "");
    EXPECT_EQ(CurrentSearch("mock-2"), "");
  }
}

TEST_F(TeamSearchTest, AFindByOneRobotStopsTheOther) {
  auto request = Request();
  request.clear_targets();
  request.add_targets("glasses");
  request.set_stop_when_found(true);
  v1::Search started;
  ASSERT_TRUE(Start(request, &started).ok());
  const auto events = Watch(started.id());
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().state(), v1::SUCCEEDED) << events.back().message();
  // mock-2 starts beside the side table: it finds them, and mock-1 searches no more.
  std::string finder;
  for (const auto& e : events) {
    for (const auto& d : e.detections())
      if (d.accepted()) finder = e.robot();
  }
  EXPECT_EQ(finder, "mock-2");
  const auto searched = SearchedBy(events);
  EXPECT_LT(searched.size(), 5u);
  EXPECT_EQ(CurrentSearch("mock-1"), "");
  EXPECT_EQ(CurrentSearch("mock-2"), "");
}

TEST_F(TeamSearchTest, AStuckRobotHandsItsLocationsToTheOther) {
  mocks["mock-2"].robot->Script("navigate", std::vector<hw::ScriptedOutcome>(100, {kBlocked, 0}));
  v1::Search started;
  ASSERT_TRUE(Start(Request(v1::NORMAL), &started).ok());
  const auto events = Watch(started.id());
  ASSERT_FALSE(events.empty());
  const auto handed = std::find_if(events.begin(), events.end(), [](const auto& e) {
    return e.kind() == v1::SearchEvent::NOTE &&
           e.message().find("the other robots take over") != std::string::npos;
  });
  ASSERT_NE(handed, events.end());
  EXPECT_EQ(handed->robot(), "mock-2");
  EXPECT_EQ(handed->message().rfind("mock-2 is stuck", 0), 0u) << handed->message();
  // mock-1 searches every location, the one mock-2 could not reach included.
  const auto searched = SearchedBy(events);
  EXPECT_EQ(searched.size(), 5u);
  for (const auto& [location, by] : searched) {
    EXPECT_EQ(by, std::vector<std::string>{"mock-1"}) << location;
  }
  EXPECT_EQ(events.back().state(), v1::EXHAUSTED) << events.back().message();
  EXPECT_EQ(events.back().unsearched_size(), 0);
}

TEST_F(TeamSearchTest, WhatNeitherRobotReachesIsListedUnsearched) {
  for (const auto& [id, m] : mocks) {
    m.robot->Script("navigate", std::vector<hw::ScriptedOutcome>(100, {kBlocked, 0}));
  }
  v1::Search started;
  ASSERT_TRUE(Start(Request(), &started).ok());
  const auto events = Watch(started.id());
  ASSERT_FALSE(events.empty());
  const auto& last = events.back();
  EXPECT_EQ(last.state(), v1::INCOMPLETE) << last.message();
  EXPECT_EQ(last.unsearched_size(), 5);
  EXPECT_NE(last.message().find("mock-1 "), std::string::npos) << last.message();
  EXPECT_NE(last.message().find("mock-2 "), std::string::npos) << last.message();
}

TEST_F(TeamSearchTest, ACancelStopsEveryRobot) {
  // Both robots stall on their first drive until they are told to stop.
  for (const auto& [id, m] : mocks) m.robot->Script("navigate", {{Status::Ok(), 30.0}});
  v1::Search started;
  ASSERT_TRUE(Start(Request(), &started).ok());
  const auto driving = [&] {
    return std::all_of(mocks.begin(), mocks.end(), [](const auto& m) {
      const auto calls = m.second.robot->calls();
      return std::any_of(calls.begin(), calls.end(),
                         [](const auto& c) { return c.rfind("navigate", 0) == 0; });
    });
  };
  for (int i = 0; i < 500 && !driving(); ++i) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(driving());
  v1::CancelSearchRequest cancel;
  cancel.set_id(started.id());
  v1::Search cancelled;
  ASSERT_TRUE(search->CancelSearch(Ctx().get(), cancel, &cancelled).ok());
  const auto events = Watch(started.id());
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().state(), v1::CANCELLED) << events.back().message();
  EXPECT_EQ(CurrentSearch("mock-1"), "");
  EXPECT_EQ(CurrentSearch("mock-2"), "");
}

// Both robots are sent through one narrow doorway: they take turns. The second waits (and says
// so) until the first has arrived: their drives do not overlap.
TEST_F(TeamSearchTest, TwoRobotsTakeTurnsThroughANarrowDoorway) {
  ImportDoorwayHome();
  for (const auto& [id, m] : mocks) m.robot->Script("navigate", {{Status::Ok(), 0.4}});
  v1::StartSearchRequest request = Request();
  request.set_map("doorway");
  request.clear_targets();
  request.add_targets("keys");  // nowhere: both tables are searched
  v1::Search started;
  const auto status = Start(request, &started);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const auto events = Watch(started.id());
  EXPECT_EQ(SearchedBy(events).size(), 2u) << "both tables searched";
  std::map<std::string, std::vector<std::pair<int64_t, int64_t>>> drives;  // robot -> [from, to]
  std::vector<std::string> waits;
  for (const auto& e : events) {
    if (e.kind() == v1::SearchEvent::NAVIGATING) drives[e.robot()].push_back({e.sequence(), -1});
    if (e.kind() == v1::SearchEvent::ARRIVED) drives[e.robot()].back().second = e.sequence();
    if (e.kind() == v1::SearchEvent::NOTE &&
        e.message().find("to clear a narrow passage") != std::string::npos) {
      waits.push_back(e.message());
    }
  }
  ASSERT_EQ(drives.size(), 2u) << "each robot drives";
  const auto first = drives["mock-1"].front(), second = drives["mock-2"].front();
  ASSERT_GT(first.second, 0);
  ASSERT_GT(second.second, 0);
  EXPECT_TRUE(first.second < second.first || second.second < first.first)
      << "mock-1 drove over [" << first.first << ", " << first.second << "], mock-2 over ["
      << second.first << ", " << second.second << "]";
  ASSERT_EQ(waits.size(), 1u);
  EXPECT_NE(waits[0].find("waits for mock-"), std::string::npos) << waits[0];
}

// The mocks, and two simulated robots of different speeds, not yet placed on a map.
struct TeamSearchPlanTest : TeamSearchTest {
  void ConfigureOptions(server::ServerOptions& options) override {
    TeamSearchTest::ConfigureOptions(options);
    options.add_robots = [mocks = options.add_robots](server::RobotRegistry& registry) {
      SEEKD_RETURN_IF_ERROR(mocks(registry));
      for (const auto& [id, speed] : {std::pair{"sim-slow", 0.3}, std::pair{"sim-fast", 0.9}}) {
        server::RobotConfig config;
        config.id = id;
        config.adapter = "sim";
        config.sim.max_linear_mps = speed;
        SEEKD_RETURN_IF_ERROR(registry.AddConfigured(config));
      }
      return Status::Ok();
    };
  }

  static v1::PlanSearchRequest Plan(const std::vector<std::string>& robots, int starts) {
    v1::PlanSearchRequest r;
    r.set_map("arena");
    r.add_targets("glasses");
    r.add_targets("keys");
    r.set_cost_function(v1::EXPECTED_TIME);
    r.set_distance(v1::PATH);
    for (const auto& robot : robots) r.add_robots(robot);
    for (int i = 0; i < starts; ++i) {
      v1::Pose2D* start = r.add_starts();
      start->set_x(8.5);
      start->set_y(6.5);
    }
    return r;
  }

  grpc::Status PlanFor(const v1::PlanSearchRequest& request, v1::SearchPlan* plan) {
    return search->PlanSearch(Ctx().get(), request, plan);
  }
};

// A plan for robots is timed at each one's pace: from one start, the robot three times as fast
// takes more of the locations, and its travel is timed at its own speed.
TEST_F(TeamSearchPlanTest, APlanForRobotsTimesEachShareAtItsRobotsPace) {
  v1::SearchPlan plan;
  auto status = PlanFor(Plan({"sim-fast", "sim-slow"}, 2), &plan);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(plan.shares_size(), 2);
  const auto& fast = plan.shares(0);
  const auto& slow = plan.shares(1);
  EXPECT_GT(fast.steps_size(), slow.steps_size());
  EXPECT_EQ(fast.steps_size() + slow.steps_size(), 5) << "every location once";
  double metres = 0;
  for (const auto& step : fast.steps()) metres += step.distance_m();
  EXPECT_NEAR(fast.total_time_s(), metres / 0.9, 1e-6 * metres) << "at sim-fast's 0.9 m/s";
  // Two equally fast robots from that start: the first takes no more than the second.
  v1::SearchPlan equal;
  ASSERT_TRUE(PlanFor(Plan({}, 2), &equal).ok());
  EXPECT_LE(equal.shares(0).steps_size(), equal.shares(1).steps_size());

  // Without starts, from where each robot stands (the mocks at their poses).
  v1::SearchPlan posed;
  status = PlanFor(Plan({"mock-1", "mock-2"}, 0), &posed);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(posed.shares_size(), 2);
}

TEST_F(TeamSearchPlanTest, APlanForBadRobotsIsAClearError) {
  const struct {
    std::vector<std::string> robots;
    int starts;
    grpc::StatusCode code;
    std::string says;
  } cases[] = {
      {{"mock-1", "ghost"}, 2, grpc::StatusCode::NOT_FOUND, "no robot 'ghost'"},
      {{"mock-1", "mock-1"}, 2, grpc::StatusCode::INVALID_ARGUMENT, "named twice"},
      {{"mock-1", "mock-2"}, 1, grpc::StatusCode::INVALID_ARGUMENT, "one pose per robot"},
      {{"sim-slow", "mock-2"},
       0,
       grpc::StatusCode::FAILED_PRECONDITION,
       "robot 'sim-slow' has not said where it is; give starts"},
  };
  for (const auto& c : cases) {
    v1::SearchPlan plan;
    const auto status = PlanFor(Plan(c.robots, c.starts), &plan);
    EXPECT_EQ(status.error_code(), c.code) << c.says << ": " << status.error_message();
    EXPECT_NE(status.error_message().find(c.says), std::string::npos) << status.error_message();
  }
}

TEST_F(TeamSearchTest, ABadTeamStartsNothing) {
  struct Case {
    const char* what;
    std::function<void(v1::StartSearchRequest&)> change;
    grpc::StatusCode code;
    const char* says;
  };
  const std::vector<Case> cases = {
      {"the same robot twice", [](auto& r) { r.set_robots(1, "mock-1"); },
       grpc::StatusCode::INVALID_ARGUMENT, "named twice"},
      {"an unknown robot", [](auto& r) { r.set_robots(1, "mock-9"); }, grpc::StatusCode::NOT_FOUND,
       "mock-9"},
      {"robot and robots", [](auto& r) { r.set_robot("mock-1"); },
       grpc::StatusCode::INVALID_ARGUMENT, "not both"},
      {"one start for two robots", [](auto& r) { r.add_starts()->set_x(8.5); },
       grpc::StatusCode::INVALID_ARGUMENT, "one pose per robot"},
      {"a start off the map",
       [](auto& r) {
         r.add_starts()->set_x(8.5);
         r.add_starts()->set_x(80);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "starts[1]"},
  };
  for (const auto& c : cases) {
    auto request = Request();
    c.change(request);
    v1::Search started;
    const auto status = Start(request, &started);
    EXPECT_EQ(status.error_code(), c.code) << c.what << ": " << status.error_message();
    EXPECT_NE(status.error_message().find(c.says), std::string::npos)
        << c.what << ": " << status.error_message();
  }
  EXPECT_EQ(Searches(), 0);

  // A busy robot: mock-1 is on a search of its own; the team is refused and mock-2 stays idle.
  mocks["mock-1"].robot->Script("navigate", {{Status::Ok(), 30.0}});
  v1::StartSearchRequest alone;
  alone.set_map("arena");
  alone.add_targets("glasses");
  alone.set_robot("mock-1");
  v1::Search first;
  ASSERT_TRUE(Start(alone, &first).ok());
  v1::Search team;
  const auto busy = Start(Request(), &team);
  EXPECT_EQ(busy.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << busy.error_message();
  EXPECT_NE(busy.error_message().find("mock-1"), std::string::npos) << busy.error_message();
  EXPECT_EQ(CurrentSearch("mock-2"), "");
  EXPECT_EQ(Searches(), 1);
  v1::CancelSearchRequest cancel;
  cancel.set_id(first.id());
  ASSERT_TRUE(search->CancelSearch(Ctx().get(), cancel, &first).ok());
}

}  // namespace
}  // namespace seekd::testing
