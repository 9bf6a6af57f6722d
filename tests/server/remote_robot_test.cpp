// Searches through the `remote` adapter: seekd → driver protocol → the simulator served by a
// driver on a loopback port. The same search as the in-process simulator's, a driver that is
// down, one that goes away mid-search, and a cancel that stops the robot.
#include <gtest/gtest.h>

#include <thread>

#include "arena_robot.hpp"
#include "driver_fixture.hpp"
#include "seekd/driver/sim_world.hpp"
#include "seekd/v1/robots.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"
#include "server_fixture.hpp"
#include "watch_events.hpp"

namespace seekd::testing {
namespace {

using namespace std::chrono_literals;

// The simulator, but once it has driven somewhere its localisation reports a place far off the
// map (a driver localised on another map, or one that sends garbage).
class OffTheMap final : public hw::RobotAdapter {
 public:
  explicit OffTheMap(std::shared_ptr<hw::SimRobot> sim) : sim_(std::move(sim)) {}
  Result<Pose2D> GetPose(hw::Deadline d) override {
    if (moved_) return Pose2D{500, 500, 0};
    return sim_->GetPose(d);
  }
  Status NavigateTo(const Pose2D& goal, hw::Deadline d, std::stop_token stop) override {
    moved_ = true;
    return sim_->NavigateTo(goal, d, stop);
  }
  Status Rotate(double a, hw::Deadline d) override { return sim_->Rotate(a, d); }
  Status DriveStraight(double m, hw::Deadline d) override { return sim_->DriveStraight(m, d); }
  Status ApproachSurface(double m, hw::Deadline d) override { return sim_->ApproachSurface(m, d); }
  Result<bool> ObstructionAhead(double m, hw::Deadline d) override {
    return sim_->ObstructionAhead(m, d);
  }
  Status Stop() override { return sim_->Stop(); }
  Status TiltCamera(double p, hw::Deadline d) override { return sim_->TiltCamera(p, d); }
  hw::Placeable* placeable() override { return sim_->placeable(); }

 private:
  std::shared_ptr<hw::SimRobot> sim_;
  std::atomic<bool> moved_{false};
};

struct RemoteRobotTest : ServerTest {
  void SetUp() override {
    StartDriver(0);
    ServerTest::SetUp();
    search = v1::SearchService::NewStub(channel);
    robots = v1::RobotService::NewStub(channel);
    ImportArena();
  }

  // The arena robot of the in-process tests, in a driver of its own.
  void StartDriver(double time_scale, bool off_the_map = false) {
    const server::RobotConfig arena = ArenaSimRobot();
    auto world = driver::LoadSimWorld(ReferenceData("arena.yaml"), ReferenceData("arena.geojson"),
                                      arena.objects);
    ASSERT_TRUE(world.ok()) << world.status().ToString();
    hw::SimOptions options = arena.sim;
    options.time_scale = time_scale;
    auto clock = std::make_shared<VirtualClock>();
    sim = std::make_shared<hw::SimRobot>(std::move(world).value(), options, *arena.start, clock);
    driver::DriverIdentity id;
    id.robot_id = "remote-1";
    id.driver = "sim in a test";
    id.capabilities = {driver::pb::PLACE_AT, driver::pb::DETECT};
    id.time_scale = time_scale;
    hw::RobotAdapter::Ptr adapter = sim;
    if (off_the_map) adapter = std::make_shared<OffTheMap>(sim);
    driver_ = std::make_unique<LoopbackDriver>(id, adapter, std::make_shared<hw::SimDetector>(sim),
                                               clock);
  }

  // A new driver (see StartDriver) and a seekd that drives it, ready.
  void RestartWith(double time_scale, bool off_the_map = false) {
    driver_.reset();
    StartDriver(time_scale, off_the_map);
    StopServer();
    StartServer();
    search = v1::SearchService::NewStub(channel);
    robots = v1::RobotService::NewStub(channel);
    ASSERT_TRUE(BecomesIdle("remote-1"));
  }

  void ConfigureOptions(server::ServerOptions& options) override {
    options.robots.push_back(ArenaSimRobot());
    server::RobotConfig remote;
    remote.id = "remote-1";
    remote.adapter = "remote";
    remote.remote.robot_id = "remote-1";
    remote.remote.address = driver_->address();
    remote.remote.lease_s = 0.3;
    remote.remote.backoff_min_s = 0.05;
    remote.remote.backoff_max_s = 0.2;
    remote.call_timeout_s = 5;
    options.robots.push_back(remote);
  }

  v1::StartSearchRequest Request(const std::string& robot) const {
    v1::StartSearchRequest r;
    r.set_map("arena");
    r.add_targets("glasses");
    r.add_targets("keys");
    r.set_robot(robot);
    r.mutable_start()->set_x(8.5);
    r.mutable_start()->set_y(6.5);
    return r;
  }

  grpc::Status Start(const v1::StartSearchRequest& request, v1::Search* out) {
    return search->StartSearch(Ctx().get(), request, out);
  }

  std::vector<v1::SearchEvent> Watch(const std::string& id) { return WatchEvents(*search, id); }

  v1::Robot Robot(const std::string& id) {
    v1::GetRobotRequest request;
    request.set_id(id);
    v1::Robot robot;
    EXPECT_TRUE(robots->GetRobot(Ctx().get(), request, &robot).ok());
    return robot;
  }

  bool BecomesIdle(const std::string& id) {
    for (int i = 0; i < 500; ++i) {
      if (Robot(id).state() == v1::IDLE) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  std::shared_ptr<hw::SimRobot> sim;
  std::unique_ptr<LoopbackDriver> driver_;
  std::unique_ptr<v1::SearchService::Stub> search;
  std::unique_ptr<v1::RobotService::Stub> robots;
};

// What a watcher sees, without the ids that differ between two searches.
std::vector<std::string> Story(const std::vector<v1::SearchEvent>& events) {
  std::vector<std::string> out;
  for (const auto& e : events) {
    char line[256];
    std::snprintf(line, sizeof line, "%d %s t=%.3f (%.2f, %.2f) found=%d %s", e.kind(),
                  e.location_name().c_str(), e.elapsed_s(), e.robot_pose().x(), e.robot_pose().y(),
                  e.found_size(), e.message().c_str());
    out.push_back(line);
  }
  return out;
}

TEST_F(RemoteRobotTest, ASearchThroughTheDriverTellsTheSameStoryAsTheSimulatorInProcess) {
  ASSERT_TRUE(BecomesIdle("remote-1")) << Robot("remote-1").message();
  v1::Search local, remote;
  ASSERT_TRUE(Start(Request("sim-1"), &local).ok());
  const auto local_events = Watch(local.id());
  ASSERT_TRUE(Start(Request("remote-1"), &remote).ok());
  const auto remote_events = Watch(remote.id());

  ASSERT_FALSE(remote_events.empty());
  EXPECT_EQ(remote_events.back().state(), v1::SUCCEEDED) << remote_events.back().message();
  EXPECT_EQ(Story(remote_events), Story(local_events));
  // The driver's robot did the driving.
  const auto actions = sim->actions();
  EXPECT_GT(std::count_if(actions.begin(), actions.end(),
                          [](const std::string& a) { return a.rfind("navigate", 0) == 0; }),
            1);
}

TEST_F(RemoteRobotTest, ADriverThatIsDownMakesTheRobotUnavailableUntilItIsBack) {
  driver_->Stop();
  v1::Robot robot;
  for (int i = 0; i < 500 && (robot = Robot("remote-1")).state() != v1::UNAVAILABLE; ++i) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(robot.state(), v1::UNAVAILABLE);
  EXPECT_NE(robot.message().find("driver at " + driver_->address()), std::string::npos)
      << robot.message();

  v1::Search s;
  const grpc::Status refused = Start(Request("remote-1"), &s);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_NE(refused.error_message().find("robot 'remote-1' is unavailable"), std::string::npos)
      << refused.error_message();

  driver_->Start();
  ASSERT_TRUE(BecomesIdle("remote-1")) << Robot("remote-1").message();
  ASSERT_TRUE(Start(Request("remote-1"), &s).ok());
  EXPECT_EQ(Watch(s.id()).back().state(), v1::SUCCEEDED);
}

TEST_F(RemoteRobotTest, ADriverLostMidSearchFailsItsStepsWithTheReasonAndIsUsedAgainAfter) {
  ASSERT_NO_FATAL_FAILURE(
      RestartWith(120));  // paced: the search takes seconds, so the driver can go away during it

  v1::Search s;
  ASSERT_TRUE(Start(Request("remote-1"), &s).ok());
  grpc::ClientContext ctx;
  v1::WatchSearchRequest request;
  request.set_id(s.id());
  auto reader = search->WatchSearch(&ctx, request);
  std::vector<v1::SearchEvent> events;
  std::jthread restart;
  for (v1::SearchEvent e; reader->Read(&e);) {
    events.push_back(e);
    if (e.kind() == v1::SearchEvent::ARRIVED && !restart.joinable()) {
      driver_->Stop();  // the driver crashes, and is restarted half a second later
      restart = std::jthread([this] {
        std::this_thread::sleep_for(500ms);
        driver_->Start();
      });
    }
  }
  reader->Finish();
  ASSERT_FALSE(events.empty());
  const auto& last = events.back();
  ASSERT_EQ(last.kind(), v1::SearchEvent::FINISHED);
  // The step the lost driver failed is explained, the search waited for the driver instead of
  // giving up, and the location it was at is searched again: nothing is missed.
  bool explained = false, waited = false;
  for (const auto& e : events) {
    explained |= e.message().find("driver at " + driver_->address()) != std::string::npos;
    waited |= e.kind() == v1::SearchEvent::RECOVERY &&
              e.message().find("waiting up to 10 s for the robot's driver") != std::string::npos;
  }
  EXPECT_TRUE(explained) << "no event names the lost driver";
  EXPECT_TRUE(waited) << "the search did not wait for the driver";
  EXPECT_EQ(last.state(), v1::SUCCEEDED) << last.message();
  restart.join();
  ASSERT_TRUE(BecomesIdle("remote-1")) << Robot("remote-1").message();
  ASSERT_TRUE(Start(Request("remote-1"), &s).ok());
  EXPECT_EQ(Watch(s.id()).back().state(), v1::SUCCEEDED);
}

TEST_F(RemoteRobotTest, CancellingASearchStopsTheDriversRobot) {
  ASSERT_NO_FATAL_FAILURE(RestartWith(20));
  v1::Search s;
  ASSERT_TRUE(Start(Request("remote-1"), &s).ok());
  for (int i = 0; i < 500 && sim->actions().size() < 2; ++i) std::this_thread::sleep_for(10ms);
  v1::CancelSearchRequest cancel;
  cancel.set_id(s.id());
  v1::Search cancelled;
  ASSERT_TRUE(search->CancelSearch(Ctx().get(), cancel, &cancelled).ok());
  EXPECT_EQ(Watch(s.id()).back().state(), v1::CANCELLED);
  const auto actions = sim->actions();
  EXPECT_NE(std::find(actions.begin(), actions.end(), "stop"), actions.end());
}

TEST_F(RemoteRobotTest, APoseOffTheMapIsNotBelievedAndTheSearchSaysSo) {
  ASSERT_NO_FATAL_FAILURE(RestartWith(0, /*off_the_map=*/true));
  v1::Search s;
  ASSERT_TRUE(Start(Request("remote-1"), &s).ok());
  const auto events = Watch(s.id());
  ASSERT_FALSE(events.empty());
  int notes = 0;
  for (const auto& e : events) {
    notes += e.kind() == v1::SearchEvent::NOTE &&
             e.message().find("the robot reports a pose off the map") != std::string::npos;
    EXPECT_LT(std::abs(e.robot_pose().x()), 20) << "a pose off the map was believed";
  }
  EXPECT_EQ(notes, 1);
  // No location can be searched from a pose that is not believed, and the outcome says why.
  EXPECT_EQ(events.back().state(), v1::INCOMPLETE);
  EXPECT_NE(events.back().message().find("not believed; is it localised on this map?"),
            std::string::npos)
      << events.back().message();
}

// A robot that finds objects by category: a target it cannot find, and then a model that is not
// installed, are each refused before anything moves, with what to do.
struct RemoteRobotCategoryTest : RemoteRobotTest {
  void ConfigureOptions(server::ServerOptions& options) override {
    RemoteRobotTest::ConfigureOptions(options);
    options.robots.back().detector = "combined";
    options.models_dir = "/nonexistent-models";
  }
  grpc::Status SetCategories(const std::string& object, const std::string& category) {
    v1::SetObjectCategoriesRequest request;
    request.set_object(object);
    request.add_categories(category);
    v1::Object out;
    return objects->SetObjectCategories(Ctx().get(), request, &out);
  }
};

TEST_F(RemoteRobotCategoryTest, ATargetItCannotFindAndAMissingModelAreRefusedWithWhatToDo) {
  ASSERT_TRUE(BecomesIdle("remote-1")) << Robot("remote-1").message();
  v1::Search s;
  grpc::Status refused = Start(Request("remote-1"), &s);  // no category, no photo
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(refused.error_message().find("finds objects by category or by their reference "
                                         "images, and 'glasses' has no category; give it one "
                                         "with: seekctl object categories glasses"),
            std::string::npos)
      << refused.error_message();
  ASSERT_TRUE(SetCategories("glasses", "book").ok());
  ASSERT_TRUE(SetCategories("keys", "box").ok());
  refused = Start(Request("remote-1"), &s);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(refused.error_message().find("robot 'remote-1': detector combined cannot find "
                                         "objects by category"),
            std::string::npos)
      << refused.error_message();
  EXPECT_NE(refused.error_message().find("install-models.sh"), std::string::npos)
      << refused.error_message();
  EXPECT_EQ(Robot("remote-1").state(), v1::IDLE);
  for (const auto& a : sim->actions()) EXPECT_EQ(a, "stop") << "nothing moved";
}

}  // namespace
}  // namespace seekd::testing
