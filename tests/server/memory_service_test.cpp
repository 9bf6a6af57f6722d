// The memory of objects over gRPC: WhereIs after a real search on the simulator,
// across a restart, gone with its map; GetPriors' learned values; EXPECTED_TIME planning with
// the learned priors unless ANNOTATED is asked for; learning parameters out of range refused.
#include <gtest/gtest.h>

#include "seekd/v1/search.grpc.pb.h"
#include "server_fixture.hpp"

namespace seekd::testing {
namespace {

struct MemoryServiceTest : ServerTest {
  void SetUp() override {
    ServerTest::SetUp();
    search = v1::SearchService::NewStub(channel);
    ImportArena();
  }

  // The glasses are on the bed, where the annotation thinks them unlikely.
  void ConfigureOptions(server::ServerOptions& options) override {
    options.add_robots = [](server::RobotRegistry& registry) {
      server::RobotConfig robot;
      robot.id = "sim-1";
      robot.adapter = "sim";
      robot.sim.noise = false;
      robot.start = Pose2D{8.5, 6.5, 3.14159};
      robot.objects = {{"glasses", {1.0, 7.5}}};
      return registry.AddConfigured(robot);
    };
  }

  v1::PlanSearchRequest Plan(v1::Priors priors = v1::PRIORS_UNSPECIFIED) {
    v1::PlanSearchRequest r;
    r.set_map("arena");
    r.add_targets("glasses");
    r.mutable_start()->set_x(8.5);
    r.mutable_start()->set_y(6.5);
    r.set_cost_function(v1::EXPECTED_TIME);
    r.mutable_parameters()->set_priors(priors);
    return r;
  }

  std::string FirstStep(const v1::PlanSearchRequest& request) {
    v1::SearchPlan plan;
    auto status = search->PlanSearch(Ctx().get(), request, &plan);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return plan.steps_size() > 0 ? plan.steps(0).location_name() : "";
  }

  // Runs a search for the targets to its end; its id (and its events into `events`).
  std::string SearchFor(const std::vector<std::string>& targets = {"glasses"},
                        std::vector<v1::SearchEvent>* events = nullptr) {
    v1::StartSearchRequest start;
    start.set_map("arena");
    for (const auto& t : targets) start.add_targets(t);
    start.set_robot("sim-1");
    start.set_stop_when_found(true);
    start.set_cost_function(v1::EXPECTED_TIME);
    *start.mutable_start() = Plan().start();
    v1::Search started;
    auto status = search->StartSearch(Ctx().get(), start, &started);
    EXPECT_TRUE(status.ok()) << status.error_message();
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    v1::WatchSearchRequest watch;
    watch.set_id(started.id());
    auto reader = search->WatchSearch(&ctx, watch);
    for (v1::SearchEvent e; reader->Read(&e);) {
      if (events) events->push_back(e);
    }
    EXPECT_TRUE(reader->Finish().ok());
    return started.id();
  }

  grpc::Status WhereIs(const std::string& object, v1::WhereIsResponse* out,
                       const v1::Learning& learning = {}) {
    v1::WhereIsRequest request;
    request.set_object(object);
    *request.mutable_learning() = learning;
    return objects->WhereIs(Ctx().get(), request, out);
  }

  std::unique_ptr<v1::SearchService::Stub> search;
};

TEST_F(MemoryServiceTest, AnUnknownObjectIsNotFoundAndANeverSeenOneHasOnlyItsAnnotation) {
  v1::WhereIsResponse where;
  EXPECT_EQ(WhereIs("umbrella", &where).error_code(), grpc::StatusCode::NOT_FOUND);
  auto status = WhereIs("glasses", &where);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_FALSE(where.has_last_seen());
  EXPECT_EQ(where.searches(), 0);
  ASSERT_EQ(where.locations_size(), 5);
  for (const auto& l : where.locations()) EXPECT_DOUBLE_EQ(l.learned(), l.annotated());
  EXPECT_DOUBLE_EQ(where.locations(0).annotated(), 0.6 / (3 * 0.6 + 2 * 0.2)) << "likely first";
}

TEST_F(MemoryServiceTest, ASearchIsRememberedAcrossARestartAndLearnedFrom) {
  const std::string annotated_first = FirstStep(Plan());
  ASSERT_NE(annotated_first, "bed");
  const std::string id = SearchFor();

  StopServer();
  StartServer();
  search = v1::SearchService::NewStub(channel);
  v1::WhereIsResponse where;
  auto status = WhereIs("glasses", &where);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_TRUE(where.has_last_seen());
  EXPECT_EQ(where.last_seen().location_name(), "bed");
  EXPECT_EQ(where.last_seen().search_id(), id);
  EXPECT_GE(where.last_seen().age_s(), 0);
  EXPECT_LT(where.last_seen().age_s(), 60);
  EXPECT_NEAR(where.last_seen().position().x(), 1.0, 0.5);
  EXPECT_EQ(where.searches(), 1);
  ASSERT_GT(where.locations_size(), 0);
  EXPECT_EQ(where.locations(0).location_name(), "bed");
  EXPECT_GT(where.locations(0).learned(), where.locations(0).annotated());
  EXPECT_EQ(where.locations(0).times_found(), 1);
  int missed = 0;
  for (const auto& l : where.locations()) missed += l.times_missed();
  EXPECT_GT(missed, 0) << "the places looked at before the bed count as misses";

  v1::GetPriorsRequest priors_request;
  priors_request.set_object("glasses");
  v1::GetPriorsResponse priors;
  status = objects->GetPriors(Ctx().get(), priors_request, &priors);
  ASSERT_TRUE(status.ok()) << status.error_message();
  bool bed = false;
  for (const auto& p : priors.priors()) {
    if (p.location_name() != "bed") continue;
    bed = true;
    EXPECT_EQ(p.category(), v1::UNLIKELY) << "the annotation is the user's: never rewritten";
    EXPECT_EQ(p.times_found(), 1);
    EXPECT_NEAR(p.learned_probability(), where.locations(0).learned(), 1e-6) << "a moment later";
    EXPECT_LT(p.annotated_probability(), p.learned_probability());
  }
  EXPECT_TRUE(bed);

  EXPECT_EQ(FirstStep(Plan()), "bed") << "EXPECTED_TIME plans with what it learned";
  EXPECT_EQ(FirstStep(Plan(v1::LEARNED)), "bed");
  EXPECT_EQ(FirstStep(Plan(v1::ANNOTATED)), annotated_first);
}

TEST_F(MemoryServiceTest, ATargetFoundEarlyCountsOnlyThePlacesSearchedBeforeAsMisses) {
  const auto missed = [&](const std::string& object, v1::WhereIsResponse& where) {
    auto status = WhereIs(object, &where);
    EXPECT_TRUE(status.ok()) << status.error_message();
    int n = 0;
    for (const auto& l : where.locations()) n += l.times_missed();
    return n;
  };
  SearchFor();  // learned: the bed comes first in the next plan
  v1::WhereIsResponse glasses, phone;
  const int glasses_before = missed("glasses", glasses);
  std::vector<v1::SearchEvent> events;
  SearchFor({"glasses", "phone"}, &events);  // no phone anywhere: it goes on after the bed
  int done = 0, done_before_found = -1;
  std::string order;
  for (const auto& e : events) {
    if (e.kind() == v1::SearchEvent::LOCATION_DONE) order += e.location_name() + ", ";
    if (e.kind() == v1::SearchEvent::LOCATION_DONE) ++done;
    if (e.kind() == v1::SearchEvent::DETECTION && done_before_found < 0) done_before_found = done;
  }
  ASSERT_GE(done_before_found, 0) << order;
  EXPECT_EQ(missed("glasses", glasses) - glasses_before, done_before_found)
      << "for the glasses only the places searched before the bed are misses: " << order;
  EXPECT_EQ(missed("phone", phone), done) << "every place searched is a miss for the phone";
  EXPECT_FALSE(phone.has_last_seen());
  EXPECT_EQ(phone.searches(), 1);
}

TEST_F(MemoryServiceTest, AMapDeletedTakesItsMemoryWithIt) {
  SearchFor();
  v1::DeleteMapRequest del;
  del.set_map("arena");
  del.set_force(true);
  v1::DeleteMapResponse deleted;
  auto status = maps->DeleteMap(Ctx().get(), del, &deleted);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ImportArena();
  v1::WhereIsResponse where;
  status = WhereIs("glasses", &where);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_FALSE(where.has_last_seen());
  EXPECT_EQ(where.searches(), 0);
}

TEST_F(MemoryServiceTest, LearningParametersOutOfRangeAreRefused) {
  v1::Learning bad;
  bad.set_recency(1.0);
  v1::WhereIsResponse where;
  auto status = WhereIs("glasses", &where, bad);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("learning"), std::string::npos) << status.error_message();
  auto plan = Plan();
  plan.mutable_parameters()->mutable_learning()->set_half_life_s(-1);
  v1::SearchPlan out;
  status = search->PlanSearch(Ctx().get(), plan, &out);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  plan = Plan();
  plan.mutable_parameters()->set_priors(static_cast<v1::Priors>(97));
  status = search->PlanSearch(Ctx().get(), plan, &out);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace seekd::testing
