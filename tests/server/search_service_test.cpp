// Search execution over gRPC with the mock adapter at the hardware boundary: scripted searches
// end to end, adapter failures, cancellation, watchers, a busy robot and restarts.
#include <google/protobuf/util/time_util.h>
#include <gtest/gtest.h>

#include <thread>

#include "mock_robot.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/storage/search_repository.hpp"
#include "seekd/v1/robots.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"
#include "server_fixture.hpp"
#include "watch_events.hpp"

namespace seekd::testing {
namespace {

struct SearchServiceTest : ServerTest {
  void SetUp() override {
    robot = std::make_shared<hw::MockRobot>(Pose2D{8.5, 6.5, 0});
    detector = std::make_shared<hw::MockDetector>();
    // The glasses lie on the side table; the mock sees them from within 1.5 m.
    detector->PlaceObject(robot, "glasses", {0.55, 3.65}, 1.5);
    ServerTest::SetUp();
    search = v1::SearchService::NewStub(channel);
    ImportArena();
  }

  void ConfigureOptions(server::ServerOptions& options) override {
    options.add_robots = [this](server::RobotRegistry& registry) {
      return registry.AddReady("mock-1", "mock", robot, detector, std::make_shared<SteadyClock>(),
                               call_timeout_s, /*wall_per_robot_s=*/0.0);
    };
  }

  v1::StartSearchRequest Request(std::vector<std::string> targets = {"glasses", "keys"}) {
    v1::StartSearchRequest r;
    r.set_map("arena");
    for (const auto& t : targets) r.add_targets(t);
    r.set_robot("mock-1");
    r.mutable_start()->set_x(8.5);
    r.mutable_start()->set_y(6.5);
    return r;
  }

  v1::Search Start(const v1::StartSearchRequest& request) {
    v1::Search s;
    const grpc::Status status = search->StartSearch(Ctx().get(), request, &s);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return s;
  }

  // Reads a watch stream to its end (or until `max` events).
  std::vector<v1::SearchEvent> Watch(const std::string& id, std::int64_t after = 0,
                                     size_t max = 100000) {
    return WatchEvents(*search, id, after, max);
  }

  v1::Search Get(const std::string& id) {
    v1::GetSearchRequest r;
    r.set_id(id);
    v1::Search s;
    EXPECT_TRUE(search->GetSearch(Ctx().get(), r, &s).ok());
    return s;
  }

  static int Count(const std::vector<v1::SearchEvent>& events, v1::SearchEvent::Kind kind) {
    return static_cast<int>(std::count_if(events.begin(), events.end(),
                                          [&](const auto& e) { return e.kind() == kind; }));
  }

  static void ExpectContiguous(const std::vector<v1::SearchEvent>& events, std::int64_t first = 1) {
    for (size_t i = 0; i < events.size(); ++i) {
      EXPECT_EQ(events[i].sequence(), first + static_cast<std::int64_t>(i));
    }
  }

  std::shared_ptr<hw::MockRobot> robot;
  std::shared_ptr<hw::MockDetector> detector;
  double call_timeout_s = 5;
  std::unique_ptr<v1::SearchService::Stub> search;
};

TEST_F(SearchServiceTest, ScriptedSearchRunsEndToEnd) {
  const v1::Search started = Start(Request());
  EXPECT_EQ(started.state(), v1::PENDING);
  const auto events = Watch(started.id());
  ASSERT_FALSE(events.empty());
  ExpectContiguous(events);
  EXPECT_EQ(events.back().kind(), v1::SearchEvent::FINISHED);
  // Event times keep their fraction of a second, and never go back.
  int with_fraction = 0;
  for (size_t i = 0; i < events.size(); ++i) {
    with_fraction += events[i].time().nanos() != 0 ? 1 : 0;
    if (i > 0) {
      EXPECT_LE(google::protobuf::util::TimeUtil::TimestampToNanoseconds(events[i - 1].time()),
                google::protobuf::util::TimeUtil::TimestampToNanoseconds(events[i].time()));
    }
  }
  EXPECT_GT(with_fraction, 0);
  EXPECT_EQ(Count(events, v1::SearchEvent::PLAN_MADE), 1);
  EXPECT_EQ(Count(events, v1::SearchEvent::NAVIGATING), 5);
  EXPECT_EQ(Count(events, v1::SearchEvent::ARRIVED), 5);
  EXPECT_EQ(Count(events, v1::SearchEvent::LOCATION_DONE), 5);
  EXPECT_EQ(Count(events, v1::SearchEvent::REPLANNED), 4);
  EXPECT_GE(Count(events, v1::SearchEvent::DETECTION), 1);
  // The states go PLANNING, RUNNING, then EXHAUSTED (the keys are nowhere to be seen).
  std::vector<v1::SearchState> states;
  for (const auto& e : events) {
    if (e.kind() == v1::SearchEvent::STATE_CHANGED || e.kind() == v1::SearchEvent::FINISHED)
      states.push_back(e.state());
  }
  EXPECT_EQ(states, (std::vector<v1::SearchState>{v1::PLANNING, v1::RUNNING, v1::EXHAUSTED}));
  const v1::Search done = Get(started.id());
  EXPECT_EQ(done.state(), v1::EXHAUSTED);
  EXPECT_EQ(std::vector<std::string>(done.found().begin(), done.found().end()),
            std::vector<std::string>{"glasses"});
  EXPECT_EQ(done.last_sequence(), events.back().sequence());
  // The robot was driven: the first call goes to the first viewpoint of the plan.
  const auto calls = robot->calls();
  ASSERT_FALSE(calls.empty());
  EXPECT_EQ(calls.front().rfind("navigate", 0), 0u);
}

TEST_F(SearchServiceTest, TheSearchShowsWhatItFoundWhileItRuns) {
  std::vector<hw::ScriptedOutcome> slow(400, {Status::Ok(), 0.05});
  robot->Script("approach", slow);
  const v1::Search started = Start(Request());
  // Read up to the first detection that finds something; the stored search shows it already.
  grpc::ClientContext ctx;
  v1::WatchSearchRequest request;
  request.set_id(started.id());
  auto reader = search->WatchSearch(&ctx, request);
  v1::SearchEvent e;
  bool seen = false;
  while (!seen && reader->Read(&e))
    seen = e.kind() == v1::SearchEvent::DETECTION && e.found_size() > 0;
  ASSERT_TRUE(seen);
  const v1::Search now = Get(started.id());
  EXPECT_EQ(now.state(), v1::RUNNING);
  ASSERT_EQ(now.found_size(), 1);
  EXPECT_EQ(now.found(0), "glasses");
  ctx.TryCancel();
  reader->Finish();
  v1::CancelSearchRequest cancel;
  cancel.set_id(started.id());
  v1::Search cancelled;
  ASSERT_TRUE(search->CancelSearch(Ctx().get(), cancel, &cancelled).ok());
  Watch(started.id());
}

// An object seen from the side table but lying 0.8 m beside it, on no furniture, is not found
// at the side table (nor anywhere): each detection of it says where it was placed.
TEST_F(SearchServiceTest, ADetectionPlacedOutsideTheLocationSearchedIsNotFoundThere) {
  detector->PlaceObject(robot, "keys", {1.6, 3.65}, 1.5);
  const v1::Search started = Start(Request());
  const auto events = Watch(started.id());
  ASSERT_FALSE(events.empty());
  int keys_seen = 0;
  for (const auto& e : events) {
    for (const auto& d : e.detections()) {
      // The glasses lie on the side table: seen from next to another piece, they are not there.
      if (d.object() == "glasses") {
        EXPECT_EQ(d.accepted(), e.location_name() == "side table")
            << e.location_name() << ": " << d.reason();
      }
      if (d.object() != "keys") continue;
      ++keys_seen;
      EXPECT_FALSE(d.accepted()) << e.location_name();
      EXPECT_NE(d.reason().find("(1.60, 3.65)"), std::string::npos) << d.reason();
      EXPECT_NE(d.reason().find("m outside " + e.location_name()), std::string::npos) << d.reason();
    }
  }
  EXPECT_GT(keys_seen, 0);
  const v1::Search ended = Get(started.id());
  EXPECT_EQ(std::vector<std::string>(ended.found().begin(), ended.found().end()),
            std::vector<std::string>{"glasses"});
}

TEST_F(SearchServiceTest, StopWhenFoundEndsAsSucceeded) {
  v1::StartSearchRequest request = Request({"glasses"});
  request.set_stop_when_found(true);
  const auto events = Watch(Start(request).id());
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().state(), v1::SUCCEEDED);
  EXPECT_LT(Count(events, v1::SearchEvent::LOCATION_DONE), 5);
}

const Status kBlocked(StatusCode::kAborted, "blocked by a chair");

std::vector<hw::ScriptedOutcome> Fails(int n) {
  return std::vector<hw::ScriptedOutcome>(n, {kBlocked, 0});
}

std::vector<hw::ScriptedOutcome> Then(std::vector<hw::ScriptedOutcome> a,
                                      const std::vector<hw::ScriptedOutcome>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

const v1::SearchEvent* First(const std::vector<v1::SearchEvent>& events, v1::SearchEvent::Kind k) {
  for (const auto& e : events) {
    if (e.kind() == k) return &e;
  }
  return nullptr;
}

TEST_F(SearchServiceTest, AFailedNavigationIsRecoveredAndTheViewpointReached) {
  robot->Script("navigate", Fails(1));
  const auto events = Watch(Start(Request()).id());
  ASSERT_EQ(Count(events, v1::SearchEvent::RECOVERY), 1);
  EXPECT_NE(First(events, v1::SearchEvent::RECOVERY)->message().find("blocked by a chair"),
            std::string::npos);
  EXPECT_EQ(Count(events, v1::SearchEvent::VIEWPOINT_SKIPPED), 0);
  EXPECT_EQ(Count(events, v1::SearchEvent::ARRIVED), 5);
  EXPECT_EQ(events.back().state(), v1::EXHAUSTED);  // the keys are nowhere
}

// The navigate calls' goals, "x y", in order.
std::vector<std::string> NavigationGoals(const hw::MockRobot& robot) {
  std::vector<std::string> goals;
  for (const auto& c : robot.calls()) {
    if (c.rfind("navigate ", 0) == 0) goals.push_back(c.substr(9));
  }
  return goals;
}

TEST_F(SearchServiceTest, AnotherViewpointIsTheLastRecovery) {
  // The viewpoint cannot be reached even after re-localising, turning and backing up; another
  // of the location's candidates can.
  robot->Script("navigate", Fails(4));
  const v1::Search started = Start(Request());
  const auto events = Watch(started.id());
  std::vector<std::string> recoveries;
  for (const auto& e : events) {
    if (e.kind() == v1::SearchEvent::RECOVERY) recoveries.push_back(e.message());
  }
  ASSERT_EQ(recoveries.size(), 4u);
  EXPECT_EQ(recoveries[0].rfind("re-localising", 0), 0u) << recoveries[0];
  EXPECT_EQ(recoveries[3].rfind("trying another viewpoint", 0), 0u) << recoveries[3];
  const auto goals = NavigationGoals(*robot);
  ASSERT_GE(goals.size(), 5u);
  EXPECT_EQ(goals[1], goals[0]);  // the recoveries retry the same viewpoint...
  EXPECT_NE(goals[4], goals[0]);  // ...until another one is chosen
  EXPECT_EQ(Count(events, v1::SearchEvent::VIEWPOINT_SKIPPED), 0);
  EXPECT_EQ(Count(events, v1::SearchEvent::ARRIVED), 5);
  EXPECT_EQ(events.back().state(), v1::EXHAUSTED);
  EXPECT_EQ(events.back().unsearched_size(), 0);
}

TEST_F(SearchServiceTest, FailingToReturnToTheStartIsRecoveredThenRetried) {
  // Step-by-step at the first location: the sensor sees an obstruction, and the way back to
  // the location's start fails, with each recovery after it (no other viewpoint stands in for
  // the start). That location was searched only in part: it is searched again at the end.
  robot->Script("obstruction", {{kBlocked, 0}});
  robot->Script("navigate", Then({{Status::Ok(), 0}}, Fails(4)));
  const v1::Search started = Start(Request());
  const auto events = Watch(started.id());
  const std::string first = First(events, v1::SearchEvent::ARRIVED)->location_name();
  int recoveries_there = 0, arrivals_there = 0;
  const v1::SearchEvent* first_done = nullptr;
  for (const auto& e : events) {
    if (e.location_name() != first) continue;
    recoveries_there += e.kind() == v1::SearchEvent::RECOVERY;
    arrivals_there += e.kind() == v1::SearchEvent::ARRIVED;
    if (e.kind() == v1::SearchEvent::LOCATION_DONE && !first_done) first_done = &e;
  }
  EXPECT_EQ(recoveries_there, 3);  // re-localising, turning in place, backing up
  ASSERT_NE(first_done, nullptr);
  EXPECT_NE(first_done->message().find("could not return to the start"), std::string::npos)
      << first_done->message();
  EXPECT_EQ(arrivals_there, 2);  // searched again once the rest was done
  EXPECT_EQ(events.back().state(), v1::EXHAUSTED);
  EXPECT_EQ(events.back().unsearched_size(), 0);
}

TEST_F(SearchServiceTest, ALocationSearchedOnlyInPartIsNamedAsSuch) {
  // As above, with no second attempt: the search says which location was searched only in part.
  robot->Script("obstruction", {{kBlocked, 0}});
  robot->Script("navigate", Then({{Status::Ok(), 0}}, Fails(4)));
  v1::StartSearchRequest request = Request();
  request.mutable_recovery()->set_location_attempts(1);
  const v1::Search started = Start(request);
  const auto events = Watch(started.id());
  EXPECT_EQ(Count(events, v1::SearchEvent::ARRIVED), 5);
  const v1::Search done = Get(started.id());
  EXPECT_EQ(done.state(), v1::INCOMPLETE);
  ASSERT_EQ(done.unsearched_size(), 1);
  EXPECT_EQ(done.unsearched(0).location_name(),
            First(events, v1::SearchEvent::ARRIVED)->location_name());
  EXPECT_EQ(done.unsearched(0).reason().rfind("searched in part: could not return to the start", 0),
            0u)
      << done.unsearched(0).reason();
}

TEST_F(SearchServiceTest, ALocationWhoseSearchAlwaysFailsIsRetriedAsOftenAsAllowedThenNamed) {
  // Every turn fails (a robot whose base refuses to rotate): each location is reached but its
  // search fails at its first step. Each is tried location_attempts (2) times, never more.
  robot->Script("rotate", std::vector<hw::ScriptedOutcome>(
                              200, {Status(StatusCode::kInternal, "the base refuses"), 0}));
  const v1::Search started = Start(Request());
  const auto events = Watch(started.id());
  EXPECT_EQ(Count(events, v1::SearchEvent::ARRIVED), 2 * 5);
  const v1::Search done = Get(started.id());
  EXPECT_EQ(done.state(), v1::INCOMPLETE) << done.message();
  ASSERT_EQ(done.unsearched_size(), 5);
  for (const auto& u : done.unsearched()) {
    EXPECT_EQ(u.attempts(), 2) << u.location_name();
    EXPECT_NE(u.reason().find("searched in part: step failed: INTERNAL: the base refuses"),
              std::string::npos)
        << u.reason();
  }
}

TEST_F(SearchServiceTest, ALocationNotReachedIsRetriedOnceTheRestIsDone) {
  // The first location: the navigation and its four recoveries fail; the rest succeed.
  robot->Script("navigate", Fails(5));
  const v1::Search started = Start(Request());
  const auto events = Watch(started.id());
  EXPECT_EQ(Count(events, v1::SearchEvent::RECOVERY), 4 + 1);  // + the retry's announcement
  ASSERT_EQ(Count(events, v1::SearchEvent::VIEWPOINT_SKIPPED), 1);
  const std::string first = First(events, v1::SearchEvent::VIEWPOINT_SKIPPED)->location_name();
  int arrivals_there = 0;
  for (const auto& e : events) {
    arrivals_there += e.kind() == v1::SearchEvent::ARRIVED && e.location_name() == first;
  }
  EXPECT_EQ(arrivals_there, 1);
  EXPECT_EQ(Count(events, v1::SearchEvent::ARRIVED), 5);
  EXPECT_EQ(events.back().state(), v1::EXHAUSTED);
  EXPECT_EQ(Get(started.id()).unsearched_size(), 0);
}

TEST_F(SearchServiceTest, ALocationNeverReachedMakesTheSearchIncompleteNotExhausted) {
  // The first location fails with its recoveries, the next three succeed, the fourth location
  // (the last of the plan) too, then the retry of the first fails again. Visit-only: no
  // navigation at a location (step-by-step may go back to its start) changes the count.
  robot->Script(
      "navigate",
      Then(Then(Fails(5), std::vector<hw::ScriptedOutcome>(4, {Status::Ok(), 0})), Fails(5)));
  v1::StartSearchRequest request = Request();
  request.set_strategy(v1::VISIT_ONLY);
  const v1::Search started = Start(request);
  const auto events = Watch(started.id());
  EXPECT_EQ(Count(events, v1::SearchEvent::VIEWPOINT_SKIPPED), 2);
  EXPECT_EQ(events.back().state(), v1::INCOMPLETE);
  const v1::Search done = Get(started.id());
  EXPECT_EQ(done.state(), v1::INCOMPLETE);
  ASSERT_EQ(done.unsearched_size(), 1);
  EXPECT_EQ(done.unsearched(0).attempts(), 2);
  EXPECT_NE(done.unsearched(0).reason().find("blocked by a chair"), std::string::npos);
  EXPECT_NE(done.message().find("1 location not searched: " + done.unsearched(0).location_name()),
            std::string::npos)
      << done.message();
  ASSERT_EQ(events.back().unsearched_size(), 1);
}

TEST_F(SearchServiceTest, ARobotThatIsStuckEndsTheSearchNamingEveryLocationLeft) {
  robot->Script("navigate", Fails(100));
  const v1::Search started = Start(Request());
  const auto events = Watch(started.id());
  // Three locations tried (each with its recoveries), then the search ends.
  EXPECT_EQ(Count(events, v1::SearchEvent::VIEWPOINT_SKIPPED), 3);
  EXPECT_EQ(Count(events, v1::SearchEvent::ARRIVED), 0);
  const v1::Search done = Get(started.id());
  EXPECT_EQ(done.state(), v1::INCOMPLETE);
  EXPECT_NE(done.message().find("the robot is stuck"), std::string::npos) << done.message();
  EXPECT_EQ(done.unsearched_size(), 5);
  EXPECT_NE(done.message().find("5 locations not searched"), std::string::npos) << done.message();
}

struct SearchServiceStallingTest : SearchServiceTest {
  SearchServiceStallingTest() { call_timeout_s = 0.2; }
};

TEST_F(SearchServiceStallingTest, AnAdapterThatStallsFailsTheStepNotTheSearch) {
  robot->Script("navigate", {{Status::Ok(), 2.0}});  // answers after 2 s; the deadline is 0.2 s
  const auto t0 = std::chrono::steady_clock::now();
  v1::StartSearchRequest request = Request();
  request.mutable_recovery()->set_disable_recoveries(true);
  request.mutable_recovery()->set_location_attempts(1);
  const auto events = Watch(Start(request).id());
  const auto skipped = std::find_if(events.begin(), events.end(), [](const auto& e) {
    return e.kind() == v1::SearchEvent::VIEWPOINT_SKIPPED;
  });
  ASSERT_NE(skipped, events.end());
  EXPECT_NE(skipped->message().find("DEADLINE_EXCEEDED"), std::string::npos) << skipped->message();
  EXPECT_EQ(Count(events, v1::SearchEvent::LOCATION_DONE), 5);
  EXPECT_EQ(events.back().kind(), v1::SearchEvent::FINISHED);
  // The search did not wait for the stalled call.
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(60));
}

TEST_F(SearchServiceTest, CancelStopsARunningSearch) {
  // The first approaches take a second each: the search is surely running when the cancel comes.
  robot->Script("approach", {{Status::Ok(), 1.0}, {Status::Ok(), 1.0}, {Status::Ok(), 1.0}});
  const v1::Search started = Start(Request());
  const auto first = Watch(started.id(), 0, 6);  // up to the first arrival or so
  ASSERT_EQ(first.size(), 6u);
  v1::CancelSearchRequest cancel;
  cancel.set_id(started.id());
  v1::Search response;
  ASSERT_TRUE(search->CancelSearch(Ctx().get(), cancel, &response).ok());
  const auto rest = Watch(started.id(), first.back().sequence());
  ASSERT_FALSE(rest.empty());
  EXPECT_EQ(rest.back().kind(), v1::SearchEvent::FINISHED);
  EXPECT_EQ(rest.back().state(), v1::CANCELLED);
  EXPECT_EQ(Get(started.id()).state(), v1::CANCELLED);
  EXPECT_LT(Count(rest, v1::SearchEvent::LOCATION_DONE), 5);
}

// Regression: a cancel never told the robot to stop; the search waited for
// the motion under way to end by itself.
TEST_F(SearchServiceTest, CancelTellsTheRobotToStopDuringAMotion) {
  // The first approach would take 30 s of wall time (past the 5 s call deadline).
  robot->Script("approach", {{Status::Ok(), 30.0}});
  const v1::Search started = Start(Request());
  std::vector<v1::SearchEvent> seen;
  while (Count(seen, v1::SearchEvent::ARRIVED) == 0) {
    const auto more = Watch(started.id(), seen.empty() ? 0 : seen.back().sequence(), 1);
    ASSERT_FALSE(more.empty());
    seen.insert(seen.end(), more.begin(), more.end());
  }
  // Arrived at the first viewpoint: the approach is under way (or about to be).
  while (robot->calls().back().rfind("approach", 0) != 0) std::this_thread::yield();
  v1::CancelSearchRequest cancel;
  cancel.set_id(started.id());
  v1::Search response;
  ASSERT_TRUE(search->CancelSearch(Ctx().get(), cancel, &response).ok());
  const auto rest = Watch(started.id(), seen.back().sequence());
  ASSERT_FALSE(rest.empty());
  EXPECT_EQ(rest.back().state(), v1::CANCELLED);
  const auto calls = robot->calls();
  const auto approach = std::find_if(calls.begin(), calls.end(),
                                     [](const auto& c) { return c.rfind("approach", 0) == 0; });
  ASSERT_NE(approach, calls.end());
  // The stop came during the approach: nothing moved the robot between them.
  ASSERT_NE(approach + 1, calls.end());
  EXPECT_EQ(*(approach + 1), "stop");
}

TEST_F(SearchServiceTest, TwoWatchersReceiveIdenticalSequences) {
  std::vector<hw::ScriptedOutcome> slow(100, {Status::Ok(), 0.005});
  robot->Script("drive", slow);
  const v1::Search started = Start(Request());
  std::vector<v1::SearchEvent> a, b;
  std::thread ta([&] { a = Watch(started.id()); });
  std::thread tb([&] { b = Watch(started.id()); });
  ta.join();
  tb.join();
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a[i].SerializeAsString(), b[i].SerializeAsString()) << i;
  ExpectContiguous(a);
  // A late watcher replays the same log from storage.
  const auto replay = Watch(started.id());
  ASSERT_EQ(replay.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(replay[i].SerializeAsString(), a[i].SerializeAsString());
}

// A watcher that stops reading, on a channel whose flow-control window holds only a few events
// (so seekd's writes to it stay pending), holds up neither the search nor another watcher: both
// end while it has read one event; then it reads the rest, the same events as the other.
TEST_F(SearchServiceTest, ASlowWatcherSlowsNeitherTheRobotNorOtherWatchers) {
  std::vector<hw::ScriptedOutcome> paced(100, {Status::Ok(), 0.005});
  robot->Script("drive", paced);
  const v1::Search started = Start(Request());
  grpc::ChannelArguments narrow;
  narrow.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  narrow.SetInt(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, 1024);
  auto slow_stub = v1::SearchService::NewStub(grpc::CreateCustomChannel(
      "127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials(), narrow));
  grpc::ClientContext slow_ctx;
  slow_ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  v1::WatchSearchRequest slow_request;
  slow_request.set_id(started.id());
  auto slow_reader = slow_stub->WatchSearch(&slow_ctx, slow_request);
  std::vector<v1::SearchEvent> slow(1);
  ASSERT_TRUE(slow_reader->Read(&slow[0]));

  const std::vector<v1::SearchEvent> fast = Watch(started.id());  // to the end
  ASSERT_FALSE(fast.empty());
  EXPECT_EQ(fast.back().kind(), v1::SearchEvent::FINISHED);
  const v1::Search ended = Get(started.id());
  EXPECT_TRUE(ended.state() == v1::SUCCEEDED || ended.state() == v1::EXHAUSTED ||
              ended.state() == v1::INCOMPLETE)
      << v1::SearchState_Name(ended.state()) << ": " << ended.message();
  // Far more than the narrow window holds: seekd had writes to the slow watcher pending.
  ASSERT_GT(fast.size(), 50u);

  for (v1::SearchEvent e; slow_reader->Read(&e);) slow.push_back(e);
  EXPECT_TRUE(slow_reader->Finish().ok());
  ASSERT_EQ(slow.size(), fast.size());
  for (size_t i = 0; i < fast.size(); ++i) {
    EXPECT_EQ(slow[i].SerializeAsString(), fast[i].SerializeAsString()) << "event " << i;
  }
}

TEST_F(SearchServiceTest, AReconnectingWatcherMissesNothing) {
  std::vector<hw::ScriptedOutcome> slow(100, {Status::Ok(), 0.005});
  robot->Script("drive", slow);
  const v1::Search started = Start(Request());
  const auto first = Watch(started.id(), 0, 7);
  ASSERT_EQ(first.size(), 7u);
  const auto second = Watch(started.id(), first.back().sequence());
  ASSERT_FALSE(second.empty());
  std::vector<v1::SearchEvent> all = first;
  all.insert(all.end(), second.begin(), second.end());
  ExpectContiguous(all);
  EXPECT_EQ(all.back().kind(), v1::SearchEvent::FINISHED);
  EXPECT_EQ(all.size(), Watch(started.id()).size());
}

TEST_F(SearchServiceTest, ASecondSearchOnABusyRobotIsRefused) {
  robot->Script("approach", {{Status::Ok(), 1.0}, {Status::Ok(), 1.0}});
  const v1::Search first = Start(Request());
  v1::Search second;
  const grpc::Status status = search->StartSearch(Ctx().get(), Request(), &second);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(status.error_message().find("busy"), std::string::npos);
  v1::ListSearchesResponse list;
  ASSERT_TRUE(search->ListSearches(Ctx().get(), {}, &list).ok());
  EXPECT_EQ(list.searches_size(), 1);  // the refused one was not stored
  v1::CancelSearchRequest cancel;
  cancel.set_id(first.id());
  v1::Search cancelled;
  ASSERT_TRUE(search->CancelSearch(Ctx().get(), cancel, &cancelled).ok());
  Watch(first.id());
  // Free again: a new search starts.
  v1::Search third;
  EXPECT_TRUE(search->StartSearch(Ctx().get(), Request(), &third).ok());
  Watch(third.id());
}

TEST_F(SearchServiceTest, BadStartRequestsAreRefusedAndStoreNothing) {
  struct Case {
    std::string what;
    grpc::StatusCode code;
    std::function<void(v1::StartSearchRequest&)> edit;
  };
  const std::vector<Case> cases = {
      {"unknown robot", grpc::StatusCode::NOT_FOUND, [](auto& r) { r.set_robot("r2d2"); }},
      {"no robot", grpc::StatusCode::INVALID_ARGUMENT, [](auto& r) { r.clear_robot(); }},
      {"unknown object", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) { r.add_targets("umbrella"); }},
      {"no targets", grpc::StatusCode::INVALID_ARGUMENT, [](auto& r) { r.clear_targets(); }},
      {"unknown map", grpc::StatusCode::NOT_FOUND, [](auto& r) { r.set_map("attic"); }},
      {"start off the map", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) { r.mutable_start()->set_x(40); }},
      {"unknown strategy", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) { r.set_strategy(static_cast<v1::Strategy>(9)); }},
  };
  for (const auto& c : cases) {
    v1::StartSearchRequest request = Request();
    c.edit(request);
    v1::Search s;
    EXPECT_EQ(search->StartSearch(Ctx().get(), request, &s).error_code(), c.code) << c.what;
  }
  v1::ListSearchesResponse list;
  ASSERT_TRUE(search->ListSearches(Ctx().get(), {}, &list).ok());
  EXPECT_EQ(list.searches_size(), 0);
  v1::GetSearchRequest get;
  get.set_id("search-77");
  v1::Search none;
  EXPECT_EQ(search->GetSearch(Ctx().get(), get, &none).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(SearchServiceTest, ASearchRunningAtShutdownIsInterruptedAfterTheRestart) {
  // The first approach (after event 5, ARRIVED) takes seconds: the server stops meanwhile.
  robot->Script("approach", {{Status::Ok(), 2.0}});
  const v1::Search started = Start(Request());
  const auto before = Watch(started.id(), 0, 5);
  ASSERT_EQ(before.size(), 5u);
  StopServer();
  StartServer();
  search = v1::SearchService::NewStub(channel);
  const v1::Search after = Get(started.id());
  EXPECT_EQ(after.state(), v1::INTERRUPTED);
  const auto events = Watch(started.id());
  ASSERT_GE(events.size(), before.size());
  for (size_t i = 0; i < before.size(); ++i)
    EXPECT_EQ(events[i].SerializeAsString(), before[i].SerializeAsString());
  EXPECT_EQ(events.back().kind(), v1::SearchEvent::FINISHED);
  EXPECT_EQ(events.back().state(), v1::INTERRUPTED);
  ExpectContiguous(events);
}

TEST_F(SearchServiceTest, ASearchLeftRunningByACrashIsInterruptedAtStart) {
  // A crash leaves a RUNNING row behind; write one straight into the database, then restart.
  StopServer();
  {
    auto db = storage::Database::Open(dir.path() / "seekd.db", storage::SeekdMigrations()).value();
    storage::SearchRepository repo(*db);
    auto s = repo.Create({"arena", "mock-1", {"keys"}, "step-by-step", "normal", "{}", ""}).value();
    ASSERT_TRUE(repo.Update(s.id, storage::SearchState::kRunning, {"keys"}, "").ok());
    ASSERT_TRUE(repo.AppendEvent(s.id, "STATE_CHANGED",
                                 R"({"v": 1, "kind": "STATE_CHANGED", "state": "RUNNING"})")
                    .ok());
    ASSERT_TRUE(repo.AppendEvent(s.id, "DETECTION",
                                 R"({"v": 1, "kind": "DETECTION", "elapsed_s": 42.5,
                                     "locations_done": 2, "locations_total": 5,
                                     "robot_pose": {"x": 1.5, "y": 2.5}, "found": ["keys"]})")
                    .ok());
  }
  StartServer();
  search = v1::SearchService::NewStub(channel);
  const v1::Search s = Get("search-1");
  EXPECT_EQ(s.state(), v1::INTERRUPTED);
  const auto events = Watch("search-1");
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].state(), v1::RUNNING);
  const v1::SearchEvent& finished = events[2];
  EXPECT_EQ(finished.kind(), v1::SearchEvent::FINISHED);
  EXPECT_EQ(finished.state(), v1::INTERRUPTED);
  // Regression: this event said found: [] with no time or progress.
  ASSERT_EQ(finished.found_size(), 1);
  EXPECT_EQ(finished.found(0), "keys");
  EXPECT_DOUBLE_EQ(finished.elapsed_s(), 42.5);
  EXPECT_EQ(finished.locations_done(), 2);
  EXPECT_DOUBLE_EQ(finished.robot_pose().x(), 1.5);
  EXPECT_GT(finished.time().seconds(), 1'700'000'000);
}

TEST_F(SearchServiceTest, RobotsAreListedWithTheirState) {
  auto robots = v1::RobotService::NewStub(channel);
  v1::ListRobotsResponse list;
  ASSERT_TRUE(robots->ListRobots(Ctx().get(), {}, &list).ok());
  ASSERT_EQ(list.robots_size(), 1);
  EXPECT_EQ(list.robots(0).id(), "mock-1");
  EXPECT_EQ(list.robots(0).state(), v1::IDLE);
  EXPECT_DOUBLE_EQ(list.robots(0).pose().x(), 8.5);
  v1::GetRobotRequest get;
  get.set_id("nobody");
  v1::Robot r;
  EXPECT_EQ(robots->GetRobot(Ctx().get(), get, &r).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(SearchServiceTest, AMapWithSearchesIsDeletedOnlyWhenForced) {
  Watch(Start(Request()).id());
  v1::DeleteMapRequest request;
  request.set_map("arena");
  request.set_force(false);
  v1::DeleteMapResponse response;
  // Locations refer to it as well; with force the searches go too.
  EXPECT_EQ(maps->DeleteMap(Ctx().get(), request, &response).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
  request.set_force(true);
  ASSERT_TRUE(maps->DeleteMap(Ctx().get(), request, &response).ok());
  v1::ListSearchesResponse list;
  ASSERT_TRUE(search->ListSearches(Ctx().get(), {}, &list).ok());
  EXPECT_EQ(list.searches_size(), 0);
}

// Regression: DeleteMap with force deleted a running search and its events,
// and left the robot busy on a search that no longer existed.
TEST_F(SearchServiceTest, DeleteMapRefusesWhileASearchRunsOnTheMapEvenWithForce) {
  robot->Script("approach", {{Status::Ok(), 1.0}, {Status::Ok(), 1.0}});
  const v1::Search running = Start(Request());
  v1::DeleteMapRequest request;
  request.set_map("arena");
  request.set_force(true);
  v1::DeleteMapResponse response;
  const grpc::Status refused = maps->DeleteMap(Ctx().get(), request, &response);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(refused.error_message().find(running.id()), std::string::npos)
      << refused.error_message();
  EXPECT_EQ(Get(running.id()).map_id(), running.map_id());  // still there
  v1::CancelSearchRequest cancel;
  cancel.set_id(running.id());
  v1::Search cancelled;
  ASSERT_TRUE(search->CancelSearch(Ctx().get(), cancel, &cancelled).ok());
  Watch(running.id());
  EXPECT_TRUE(maps->DeleteMap(Ctx().get(), request, &response).ok());
}

}  // namespace
}  // namespace seekd::testing
