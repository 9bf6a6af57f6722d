// The `remote` adapter against a real driver on a loopback port (DriverService around the mock
// robot): sessions, the robot id check, deadlines, cancels, garbage, and a driver that goes away
// and comes back.
#include "seekd/hw/remote.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <future>
#include <limits>
#include <thread>

#include "driver_fixture.hpp"
#include "mock_robot.hpp"

namespace seekd::testing {
namespace {

using namespace std::chrono_literals;

hw::Deadline In(std::chrono::milliseconds ms) { return std::chrono::steady_clock::now() + ms; }

bool Eventually(const std::function<bool()>& condition, std::chrono::milliseconds within = 5s) {
  const auto end = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return condition();
}

bool Called(const hw::MockRobot& robot, const std::string& call) {
  const auto calls = robot.calls();
  return std::find(calls.begin(), calls.end(), call) != calls.end();
}

// A robot whose localisation reports whatever the test says.
class PoseRobot final : public hw::RobotAdapter {
 public:
  Pose2D pose;
  Result<Pose2D> GetPose(hw::Deadline) override { return pose; }
  Status NavigateTo(const Pose2D&, hw::Deadline, std::stop_token) override {
    return Status::Ok();
  }
  Status Rotate(double, hw::Deadline) override { return Status::Ok(); }
  Status DriveStraight(double, hw::Deadline) override { return Status::Ok(); }
  Status ApproachSurface(double, hw::Deadline) override { return Status::Ok(); }
  Result<bool> ObstructionAhead(double, hw::Deadline) override { return false; }
  Status Stop() override { return Status::Ok(); }
  Status TiltCamera(double, hw::Deadline) override { return Status::Ok(); }
};

struct RemoteTest : ::testing::Test {
  hw::RemoteOptions Options(const std::string& robot_id = "robot-1") const {
    hw::RemoteOptions o;
    o.robot_id = robot_id;
    o.address = driver->address();
    o.lease_s = 0.3;
    o.backoff_min_s = 0.05;
    o.backoff_max_s = 0.2;
    return o;
  }

  std::shared_ptr<hw::MockRobot> robot = std::make_shared<hw::MockRobot>();
  std::shared_ptr<hw::MockDetector> detector = std::make_shared<hw::MockDetector>();
  std::shared_ptr<VirtualClock> clock = std::make_shared<VirtualClock>();
  std::unique_ptr<LoopbackDriver> driver =
      std::make_unique<LoopbackDriver>(MockIdentity(), robot, detector, clock);
};

TEST_F(RemoteTest, DrivesTheRobotThroughTheDriverOnItsClock) {
  hw::RemoteRobot remote(Options());
  ASSERT_TRUE(remote.WaitReady(5s).ok()) << remote.Health().ToString();
  EXPECT_EQ(remote.info()->driver, "test driver");
  EXPECT_TRUE(remote.info()->detect);
  EXPECT_FALSE(remote.info()->place_at);

  clock->Advance(42);
  ASSERT_TRUE(remote.NavigateTo({1, 2, 0}, In(2s), {}).ok());
  EXPECT_TRUE(Called(*robot, "navigate 1.00 2.00"));
  EXPECT_DOUBLE_EQ(remote.clock()->NowS(), 42);
  auto pose = remote.GetPose(In(1s));
  ASSERT_TRUE(pose.ok());
  EXPECT_DOUBLE_EQ(pose->x, 1);
  EXPECT_DOUBLE_EQ(pose->y, 2);

  detector->Script({{{"glasses", 0.9, {0.5, 3.5}, ""}}});
  auto seen = remote.Detect({"glasses"}, 2, In(1s));
  ASSERT_TRUE(seen.ok()) << seen.status().ToString();
  ASSERT_EQ(seen->size(), 1u);
  EXPECT_EQ((*seen)[0].object, "glasses");
  EXPECT_DOUBLE_EQ((*seen)[0].position.y(), 3.5);

  // Placing is a capability this driver does not have.
  EXPECT_EQ(remote.placeable(), nullptr);
  EXPECT_EQ(remote.PlaceAt({0, 0, 0}, In(1s)).code(), StatusCode::kUnimplemented);
}

// A driver that describes its camera in 3D and says TILT_CAMERA: seekd knows the camera model
// (what it needs to look at each level of a shelf) and its tilts reach the robot. A driver that
// says neither is looked at as before, and its camera does not tilt.
TEST_F(RemoteTest, ATiltingHeadIsDescribedAndCommandedThroughTheDriver) {
  auto id = MockIdentity();
  id.capabilities.push_back(driver::pb::TILT_CAMERA);
  id.camera.set_horizontal_fov_rad(1.0);
  id.camera.set_range_m(3.0);
  id.camera.set_mount_height_m(1.3);
  id.camera.set_pitch_min_rad(0.0);
  id.camera.set_pitch_max_rad(0.9);
  id.camera.set_vertical_fov_rad(0.8);
  driver = std::make_unique<LoopbackDriver>(id, robot, detector, clock);
  {
    hw::RemoteRobot remote(Options());
    ASSERT_TRUE(remote.WaitReady(5s).ok()) << remote.Health().ToString();
    ASSERT_TRUE(remote.info()->camera);
    EXPECT_DOUBLE_EQ(remote.info()->camera->mount_height_m, 1.3);
    EXPECT_DOUBLE_EQ(remote.info()->camera->pitch_max_rad, 0.9);
    EXPECT_DOUBLE_EQ(remote.info()->camera->vertical_fov_rad, 0.8);
    ASSERT_TRUE(remote.TiltCamera(0.6, In(1s)).ok());
    EXPECT_TRUE(Called(*robot, "tilt 0.60"));
    robot->Script("tilt", {{Status::InvalidArgument("pitch 1.2 is outside the head's range")}});
    EXPECT_EQ(remote.TiltCamera(1.2, In(1s)).code(), StatusCode::kInvalidArgument);
  }

  driver = std::make_unique<LoopbackDriver>(MockIdentity(), robot, detector, clock);
  hw::RemoteRobot plain(Options());
  ASSERT_TRUE(plain.WaitReady(5s).ok()) << plain.Health().ToString();
  EXPECT_FALSE(plain.info()->camera);
  EXPECT_EQ(plain.TiltCamera(0.6, In(1s)).code(), StatusCode::kUnimplemented);
}

TEST_F(RemoteTest, RefusesADriverThatReportsAnotherRobot) {
  hw::RemoteRobot remote(Options("robot-2"));
  ASSERT_TRUE(Eventually([&] { return remote.Health().code() == StatusCode::kFailedPrecondition; }))
      << remote.Health().ToString();
  EXPECT_NE(remote.Health().message().find("serves robot 'robot-1', not 'robot-2'"),
            std::string::npos)
      << remote.Health().message();
  EXPECT_EQ(remote.NavigateTo({1, 2, 0}, In(1s), {}).code(), StatusCode::kFailedPrecondition);
  EXPECT_FALSE(Called(*robot, "navigate 1.00 2.00"));
}

TEST_F(RemoteTest, ADriverThatIsNotThereMakesTheRobotUnavailable) {
  const hw::RemoteOptions o = Options();
  const std::string address = o.address;
  driver.reset();
  hw::RemoteRobot remote(o);
  const Status health = remote.WaitReady(500ms);
  EXPECT_EQ(health.code(), StatusCode::kUnavailable);
  EXPECT_NE(health.message().find("driver at " + address), std::string::npos) << health.message();
  EXPECT_EQ(remote.Rotate(1, In(1s)).code(), StatusCode::kUnavailable);
}

TEST_F(RemoteTest, ADriverThatNeverAnswersFailsTheCallAtItsDeadlineAndIsStopped) {
  robot->Script("navigate", {{Status::Ok(), 30}});
  hw::RemoteRobot remote(Options());
  ASSERT_TRUE(remote.WaitReady(5s).ok());
  const Status s = remote.NavigateTo({1, 2, 0}, In(300ms), {});
  EXPECT_EQ(s.code(), StatusCode::kDeadlineExceeded);
  EXPECT_NE(s.message().find("did not answer NavigateTo in time"), std::string::npos);
  // The driver saw the call go and stopped the robot.
  EXPECT_TRUE(Eventually([&] { return Called(*robot, "stop"); }));
}

TEST_F(RemoteTest, CancellingANavigationCancelsItAtTheDriver) {
  robot->Script("navigate", {{Status::Ok(), 30}});
  hw::RemoteRobot remote(Options());
  ASSERT_TRUE(remote.WaitReady(5s).ok());
  std::stop_source stop;
  auto call = std::async(std::launch::async, [&] {
    return remote.NavigateTo({1, 2, 0}, In(20s), stop.get_token());
  });
  ASSERT_TRUE(Eventually([&] { return Called(*robot, "navigate 1.00 2.00"); }));
  stop.request_stop();
  ASSERT_EQ(call.wait_for(5s), std::future_status::ready);
  EXPECT_EQ(call.get().code(), StatusCode::kCancelled);
  EXPECT_TRUE(Eventually([&] { return Called(*robot, "stop"); }));
}

TEST_F(RemoteTest, PosesThatAreNotPlacesAreRefused) {
  auto liar = std::make_shared<PoseRobot>();
  driver = std::make_unique<LoopbackDriver>(MockIdentity(), liar, nullptr, clock);
  hw::RemoteRobot remote(Options());
  ASSERT_TRUE(remote.WaitReady(5s).ok());
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e9}) {
    liar->pose = {bad, 1, 0};
    const auto pose = remote.GetPose(In(1s));
    EXPECT_EQ(pose.status().code(), StatusCode::kAborted) << bad;
    EXPECT_NE(pose.status().message().find("not a place"), std::string::npos);
  }
  liar->pose = {3, 4, 0.5};
  EXPECT_TRUE(remote.GetPose(In(1s)).ok());
}

// A camera whose frames carry whatever pose the test says.
class PoseCamera final : public hw::Camera {
 public:
  hw::CameraFrame frame;
  Result<hw::CameraFrame> Capture(hw::Deadline) override { return frame; }
};

// A frame whose camera orientation is not a rotation would place its detections nowhere (a NaN
// position that no store takes): the adapter refuses it and names what is wrong.
TEST_F(RemoteTest, FramesWhoseCameraPoseIsNotARotationAreRefused) {
  auto camera = std::make_shared<PoseCamera>();
  camera->frame.data = "png";
  camera->frame.media_type = "image/png";
  camera->frame.width = 4, camera->frame.height = 3;
  camera->frame.fx = camera->frame.fy = 500, camera->frame.cx = 2, camera->frame.cy = 1.5;
  driver::DriverIdentity id = MockIdentity();
  id.capabilities.push_back(driver::pb::CAPTURE);
  driver = std::make_unique<LoopbackDriver>(id, robot, detector, clock, camera);
  hw::RemoteRobot remote(Options());
  ASSERT_TRUE(remote.WaitReady(5s).ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    double qx, qy, qz, qw;
  };
  for (const Bad& q : {Bad{nan, 0, 0, 1}, Bad{0, nan, 0, 1}, Bad{0, 0, nan, 1}, Bad{0, 0, 0, nan},
                       Bad{0, 0, 0, 0}, Bad{0.5, 0.5, 0.5, 0.9}}) {
    camera->frame.qx = q.qx, camera->frame.qy = q.qy, camera->frame.qz = q.qz;
    camera->frame.qw = q.qw;
    const auto frame = remote.Capture(In(1s));
    ASSERT_FALSE(frame.ok()) << q.qx << " " << q.qy << " " << q.qz << " " << q.qw;
    EXPECT_NE(frame.status().message().find("not a unit quaternion"), std::string::npos)
        << frame.status().message();
  }
  camera->frame.qx = 0.5, camera->frame.qy = -0.5, camera->frame.qz = 0.5;
  camera->frame.qw = -0.5;  // a camera looking along the map's x axis
  EXPECT_TRUE(remote.Capture(In(1s)).ok());
  camera->frame.z = nan;
  EXPECT_NE(remote.Capture(In(1s)).status().message().find("position is not a number"),
            std::string::npos);
}

TEST_F(RemoteTest, ADriverThatGoesAwayMidNavigationFailsTheCallAndIsUsedAgainWhenBack) {
  robot->Script("navigate", {{Status::Ok(), 30}});
  clock->Advance(100);
  hw::RemoteRobot remote(Options());
  ASSERT_TRUE(remote.WaitReady(5s).ok());
  auto call = std::async(std::launch::async, [&] {
    return remote.NavigateTo({1, 2, 0}, In(20s), {});
  });
  ASSERT_TRUE(Eventually([&] { return Called(*robot, "navigate 1.00 2.00"); }));
  driver->Stop();
  ASSERT_EQ(call.wait_for(5s), std::future_status::ready);
  const Status s = call.get();
  EXPECT_FALSE(s.ok());
  EXPECT_TRUE(Eventually([&] { return remote.Health().code() == StatusCode::kUnavailable; }));

  const double before = remote.clock()->NowS();
  EXPECT_DOUBLE_EQ(before, 100);
  auto restarted = std::make_shared<VirtualClock>();  // a restarted simulator's clock is at 0
  driver->Start(restarted);
  ASSERT_TRUE(remote.WaitReady(5s).ok()) << remote.Health().ToString();
  EXPECT_EQ(remote.sessions(), 2);
  restarted->Advance(5);
  EXPECT_TRUE(remote.NavigateTo({3, 1, 0}, In(2s), {}).ok());
  EXPECT_TRUE(Called(*robot, "navigate 3.00 1.00"));
  EXPECT_NEAR(remote.clock()->NowS(), before + 5, 1e-9);  // robot time goes on from where it was
}

// The session rule, from a client that stops sending heartbeats (seekd crashed, network cut).
TEST_F(RemoteTest, ALapsedSessionStopsTheRobotAndEndsTheMotion) {
  robot->Script("navigate", {{Status::Ok(), 30}});
  auto channel = grpc::CreateChannel(driver->address(), grpc::InsecureChannelCredentials());
  auto stub = driver::pb::RobotDriver::NewStub(channel);
  driver::pb::StartSessionRequest start;
  start.set_lease_ms(5000);  // asked for more than the protocol allows
  driver::pb::SessionReply session;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->StartSession(&ctx, start, &session).ok());
  }
  EXPECT_EQ(session.lease_ms(), 900u);
  driver::pb::NavigateToRequest go;
  go.set_session(session.session());
  go.mutable_goal()->set_x(1);
  auto call = std::async(std::launch::async, [&] {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + 20s);
    driver::pb::MotionReply reply;
    return stub->NavigateTo(&ctx, go, &reply);
  });
  // No heartbeat comes: the driver stops the robot after the lease, long before the 30 s stall.
  ASSERT_EQ(call.wait_for(10s), std::future_status::ready);
  EXPECT_EQ(call.get().error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_TRUE(Called(*robot, "stop"));
  EXPECT_TRUE(driver->service().session().empty());

  grpc::ClientContext ctx;
  driver::pb::MotionReply reply;
  const grpc::Status late = stub->NavigateTo(&ctx, go, &reply);
  EXPECT_EQ(late.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_NE(late.error_message().find("no live session"), std::string::npos);
}

TEST_F(RemoteTest, OneClientDrivesARobotAtATimeAndTheNextGetsItWhenTheLeaseLapses) {
  auto first = std::make_unique<hw::RemoteRobot>(Options());
  ASSERT_TRUE(first->WaitReady(5s).ok());
  const std::string old_session = driver->service().session();
  hw::RemoteRobot second(Options());  // e.g. a seekd that restarted while the old one hangs
  ASSERT_TRUE(
      Eventually([&] { return second.Health().code() == StatusCode::kFailedPrecondition; }));
  EXPECT_NE(second.Health().message().find("driven by another session"), std::string::npos)
      << second.Health().message();
  first.reset();  // its heartbeats stop
  ASSERT_TRUE(second.WaitReady(5s).ok()) << second.Health().ToString();
  EXPECT_NE(driver->service().session(), old_session);
  EXPECT_TRUE(Called(*robot, "stop"));  // the lapse stopped the robot
}

TEST_F(RemoteTest, BadRequestsAreInvalidArguments) {
  auto channel = grpc::CreateChannel(driver->address(), grpc::InsecureChannelCredentials());
  auto stub = driver::pb::RobotDriver::NewStub(channel);
  driver::pb::StartSessionRequest start;
  start.set_lease_ms(10);
  driver::pb::SessionReply session;
  grpc::ClientContext ctx;
  EXPECT_EQ(stub->StartSession(&ctx, start, &session).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  driver::pb::NavigateToRequest go;
  go.mutable_goal()->set_x(std::numeric_limits<double>::quiet_NaN());
  grpc::ClientContext ctx2;
  driver::pb::MotionReply reply;
  EXPECT_EQ(stub->NavigateTo(&ctx2, go, &reply).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(robot->calls().empty());
}

}  // namespace
}  // namespace seekd::testing
