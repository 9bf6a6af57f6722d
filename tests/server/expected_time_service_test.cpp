// The expected-time planner over gRPC on the reference arena: PlanSearch reports the
// expectations it minimises, refuses bad models, and a search with it runs end to end on the
// simulator (noise off), updating its belief as it goes.
#include <gtest/gtest.h>

#include <limits>
#include <set>

#include "arena_robot.hpp"
#include "seekd/v1/search.grpc.pb.h"
#include "server_fixture.hpp"
#include "watch_events.hpp"

namespace seekd::testing {
namespace {

struct ExpectedTimeServiceTest : ServerTest {
  void SetUp() override {
    ServerTest::SetUp();
    search = v1::SearchService::NewStub(channel);
    ImportArena();
  }

  void ConfigureOptions(server::ServerOptions& options) override {
    options.add_robots = [](server::RobotRegistry& registry) {
      return registry.AddConfigured(ArenaSimRobot());
    };
  }

  v1::PlanSearchRequest Plan() {
    v1::PlanSearchRequest r;
    r.set_map("arena");
    r.add_targets("glasses");
    r.add_targets("keys");
    r.mutable_start()->set_x(8.5);
    r.mutable_start()->set_y(6.5);
    r.set_cost_function(v1::EXPECTED_TIME);
    return r;
  }

  // Every event of a search, up to its end; empty if the stream fails.
  std::vector<v1::SearchEvent> WatchToEnd(const std::string& id) {
    grpc::Status ended;
    auto events = WatchEvents(*search, id, 0, 1000000, &ended);
    if (!ended.ok()) events.clear();
    return events;
  }

  std::unique_ptr<v1::SearchService::Stub> search;
};

TEST_F(ExpectedTimeServiceTest, PlanReportsTheExpectedTimeItMinimises) {
  v1::SearchPlan plan;
  auto status = search->PlanSearch(Ctx().get(), Plan(), &plan);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(plan.cost_function(), v1::EXPECTED_TIME);
  ASSERT_GT(plan.steps_size(), 1);
  EXPECT_TRUE(plan.optimal());  // the arena has fewer than 16 locations
  // location_value = P_i, cost = C_i; the objective is their product summed.
  double objective = 0, previous = 0, probability = 0;
  for (const auto& s : plan.steps()) {
    EXPECT_GT(s.location_value(), 0) << s.location_name();
    EXPECT_GT(s.cost(), previous) << s.location_name();
    previous = s.cost();
    objective += s.location_value() * s.cost();
    probability += s.location_value();
  }
  EXPECT_NEAR(plan.expected_time_s(), objective, 1e-6 * objective);
  // Each target is somewhere on the arena's locations: probability 1 each.
  EXPECT_NEAR(probability, 2.0, 1e-9);
  ASSERT_EQ(plan.expected_size(), 2);
  double per_target = 0;
  for (const auto& e : plan.expected()) {
    EXPECT_NEAR(e.probability(), 1.0, 1e-9) << e.object();
    EXPECT_GT(e.expected_time_s(), 0);
    EXPECT_LE(e.expected_time_s(), previous);
    per_target += e.expected_time_s() * e.probability();
  }
  EXPECT_NEAR(per_target, plan.expected_time_s(), 1e-6 * objective);
  EXPECT_DOUBLE_EQ(plan.parameters().probabilities().likely(), 0.6);

  // A time budget: the probability found within it grows with the budget, up to both targets.
  double last = -1;
  for (double budget : {30.0, 120.0, 600.0, 100000.0}) {
    auto r = Plan();
    r.mutable_parameters()->set_time_budget_s(budget);
    v1::SearchPlan b;
    ASSERT_TRUE(search->PlanSearch(Ctx().get(), r, &b).ok());
    EXPECT_GE(b.within_budget(), last - 1e-12) << budget;
    last = b.within_budget();
  }
  EXPECT_NEAR(last, 2.0, 1e-9);

  // Visit-only searches take no time: the plan changes to the travel alone, and is quicker.
  auto visit = Plan();
  visit.set_strategy(v1::VISIT_ONLY);
  v1::SearchPlan v;
  ASSERT_TRUE(search->PlanSearch(Ctx().get(), visit, &v).ok());
  EXPECT_LT(v.expected_time_s(), plan.expected_time_s());
}

TEST_F(ExpectedTimeServiceTest, APlanForTwoRobotsSplitsTheLocationsForLessExpectedTime) {
  v1::SearchPlan alone;
  ASSERT_TRUE(search->PlanSearch(Ctx().get(), Plan(), &alone).ok());
  auto r = Plan();
  r.clear_start();
  *r.add_starts() = Plan().start();
  r.add_starts()->set_x(2.5);
  r.mutable_starts(1)->set_y(4.5);
  v1::SearchPlan two;
  const auto status = search->PlanSearch(Ctx().get(), r, &two);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(two.shares_size(), 2);
  EXPECT_EQ(two.steps_size(), 0);
  std::multiset<std::string> planned, planned_alone;
  double sum = 0;
  for (const auto& share : two.shares()) {
    EXPECT_GT(share.steps_size(), 0);
    for (const auto& s : share.steps()) planned.insert(s.location_name());
    sum += share.expected_time_s();
  }
  for (const auto& s : alone.steps()) planned_alone.insert(s.location_name());
  EXPECT_EQ(planned, planned_alone);  // each location once, between the two
  EXPECT_NEAR(two.expected_time_s(), sum, 1e-9);
  EXPECT_LT(two.expected_time_s(), 0.8 * alone.expected_time_s());

  struct Case {
    const char* what;
    std::function<void(v1::PlanSearchRequest&)> change;
    grpc::StatusCode code;
    const char* says;
  };
  const std::vector<Case> cases = {
      {"the paper's cost", [](auto& q) { q.set_cost_function(v1::NORMAL); },
       grpc::StatusCode::INVALID_ARGUMENT, "EXPECTED_TIME"},
      {"a start off the map", [](auto& q) { q.mutable_starts(1)->set_x(80); },
       grpc::StatusCode::INVALID_ARGUMENT, "starts[1]"},
      {"a start in a wall",
       [](auto& q) {
         q.mutable_starts(1)->set_x(0.02);
         q.mutable_starts(1)->set_y(0.02);
       },
       grpc::StatusCode::FAILED_PRECONDITION, "starts[1]"},
      {"start and starts", [](auto& q) { *q.mutable_start() = q.starts(0); },
       grpc::StatusCode::INVALID_ARGUMENT, "not both"},
  };
  for (const auto& c : cases) {
    auto q = r;
    c.change(q);
    v1::SearchPlan plan;
    const auto refused = search->PlanSearch(Ctx().get(), q, &plan);
    EXPECT_EQ(refused.error_code(), c.code) << c.what << ": " << refused.error_message();
    EXPECT_NE(refused.error_message().find(c.says), std::string::npos)
        << c.what << ": " << refused.error_message();
  }
}

TEST_F(ExpectedTimeServiceTest, RefusesAModelThatMakesNoSense) {
  struct Case {
    const char* what;
    std::function<void(v1::PlanParameters*)> set;
  };
  const std::vector<Case> cases = {
      {"likely above 1", [](auto* p) { p->mutable_probabilities()->set_likely(2); }},
      {"unlikely above likely", [](auto* p) { p->mutable_probabilities()->set_unlikely(0.9); }},
      {"elsewhere 1", [](auto* p) { p->mutable_probabilities()->set_elsewhere(1); }},
      {"false alarms above detection",
       [](auto* p) {
         p->set_detection_probability(0.3);
         p->set_false_alarm_rate(0.4);
       }},
      {"negative budget", [](auto* p) { p->set_time_budget_s(-5); }},
  };
  for (const auto& c : cases) {
    auto r = Plan();
    c.set(r.mutable_parameters());
    v1::SearchPlan plan;
    const auto status = search->PlanSearch(Ctx().get(), r, &plan);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.what;
    EXPECT_FALSE(status.error_message().empty()) << c.what;
  }
}

TEST_F(ExpectedTimeServiceTest, SearchRunsEndToEndOnTheSimulator) {
  v1::StartSearchRequest r;
  r.set_map("arena");
  r.add_targets("glasses");
  r.add_targets("keys");
  r.set_robot("sim-1");
  r.set_cost_function(v1::EXPECTED_TIME);
  r.set_stop_when_found(true);
  r.mutable_start()->set_x(8.5);
  r.mutable_start()->set_y(6.5);
  v1::Search started;
  auto status = search->StartSearch(Ctx().get(), r, &started);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(started.cost_function(), v1::EXPECTED_TIME);

  const std::vector<v1::SearchEvent> events = WatchToEnd(started.id());
  ASSERT_FALSE(events.empty());
  const auto& last = events.back();
  EXPECT_EQ(last.kind(), v1::SearchEvent::FINISHED);
  EXPECT_EQ(last.state(), v1::SUCCEEDED) << last.message();
  EXPECT_EQ(last.found_size(), 2);
  // It replanned after the locations it searched (with the updated belief).
  const auto replans = std::count_if(events.begin(), events.end(), [](const auto& ev) {
    return ev.kind() == v1::SearchEvent::REPLANNED;
  });
  const auto done = std::count_if(events.begin(), events.end(), [](const auto& ev) {
    return ev.kind() == v1::SearchEvent::LOCATION_DONE;
  });
  EXPECT_GE(done, 2);
  EXPECT_GE(replans, done - 1);
}

// Regression: StartSearch placed a simulated robot at start.x, start.y with
// yaw 0, whatever start.yaw said.
TEST_F(ExpectedTimeServiceTest, AStartPoseKeepsItsYaw) {
  v1::StartSearchRequest r;
  r.set_map("arena");
  r.add_targets("glasses");
  r.set_robot("sim-1");
  r.set_stop_when_found(true);
  r.mutable_start()->set_x(8.5);
  r.mutable_start()->set_y(6.5);
  r.mutable_start()->set_yaw(1.25);
  v1::Search started;
  ASSERT_TRUE(search->StartSearch(Ctx().get(), r, &started).ok());
  const std::vector<v1::SearchEvent> events = WatchToEnd(started.id());
  ASSERT_FALSE(events.empty());
  // The pose reported with the plan, before the robot moves, is where it was placed.
  const auto posed = std::find_if(events.begin(), events.end(), [](const auto& e) {
    return e.kind() == v1::SearchEvent::PLAN_MADE;
  });
  ASSERT_NE(posed, events.end());
  EXPECT_NEAR(posed->robot_pose().yaw(), 1.25, 1e-9) << posed->DebugString();
  r.mutable_start()->set_yaw(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(search->StartSearch(Ctx().get(), r, &started).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace seekd::testing
