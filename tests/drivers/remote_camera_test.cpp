// A driver's camera through the protocol: the frame arrives with its intrinsics and pose, and
// seekd's image-based detector recognises the object in it and puts it on its table.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "driver_fixture.hpp"
#include "grid_builder.hpp"
#include "seekd/hw/remote.hpp"
#include "seekd/hw/sim/camera.hpp"
#include "seekd/hw/vision.hpp"

namespace seekd {
namespace {

using namespace std::chrono_literals;
using seekd::testing::LoopbackDriver;

hw::Deadline In(std::chrono::milliseconds d) { return std::chrono::steady_clock::now() + d; }

cv::Mat Picture() {
  return cv::imread(std::string(SEEKD_DATA_DIR) + "/images/objects/medicine.jpg",
                    cv::IMREAD_GRAYSCALE);
}

struct RemoteCameraTest : ::testing::Test {
  void SetUp() override {
    seekd::testing::GridBuilder b(8, 4);
    table = b.Table(6.0, 1.0, 7.0, 1.6);
    auto clock = std::make_shared<VirtualClock>();
    sim = std::make_shared<hw::SimRobot>(hw::SimWorld{b.Build(), {table}, {{"medicine", {6.5, 1.3}}}},
                                         hw::SimOptions{}, Pose2D{5.0, 1.3, 0}, clock);
    furniture = {{table, 0.7}};
    auto camera = std::make_shared<hw::SimCamera>(sim, furniture, [](const std::string& o) {
      return o == "medicine" ? Picture() : cv::Mat();
    });
    driver::DriverIdentity id = seekd::testing::MockIdentity();
    id.capabilities = {driver::pb::CAPTURE};
    driver = std::make_unique<LoopbackDriver>(id, sim, nullptr, clock, camera);
  }
  hw::RemoteOptions Options() const {
    hw::RemoteOptions o;
    o.robot_id = "robot-1";
    o.address = driver->address();
    return o;
  }
  maps::Polygon table;
  std::shared_ptr<hw::SimRobot> sim;
  std::vector<vision::Surface> furniture;
  std::unique_ptr<LoopbackDriver> driver;
};

TEST_F(RemoteCameraTest, TheDetectorRecognisesWhatTheDriversCameraSees) {
  auto remote = std::make_shared<hw::RemoteRobot>(Options());
  ASSERT_TRUE(remote->WaitReady(5s).ok()) << remote->Health().ToString();
  auto frame = remote->Capture(In(2s));
  ASSERT_TRUE(frame.ok()) << frame.status().ToString();
  EXPECT_EQ(frame->media_type, "image/png");
  EXPECT_EQ(frame->width, 640);
  EXPECT_DOUBLE_EQ(frame->fx, 554);
  EXPECT_NEAR(frame->x, 5.0, 1e-9);
  EXPECT_NEAR(frame->z, 1.0, 1e-9);

  vision::Recogniser r;
  auto model = r.Model("medicine", "img-1", Picture());
  ASSERT_TRUE(model.ok());
  auto shared = std::make_shared<const vision::ObjectModel>(std::move(model).value());
  hw::VisionDetector detector(
      std::make_shared<hw::RemoteCamera>(remote),
      [shared](const std::vector<std::string>&) {
        return Result<std::vector<std::shared_ptr<const vision::ObjectModel>>>(
            std::vector<std::shared_ptr<const vision::ObjectModel>>{shared});
      },
      furniture);
  auto seen = detector.Detect({"medicine"}, 2, In(5s));
  ASSERT_TRUE(seen.ok()) << seen.status().ToString();
  ASSERT_EQ(seen->size(), 1u);
  EXPECT_TRUE(maps::ContainsEvenOdd(table, seen->front().position));
  EXPECT_LT((seen->front().position - Eigen::Vector2d(6.5, 1.3)).norm(), 0.3);
}

TEST_F(RemoteCameraTest, ADriverWithoutACameraSaysSo) {
  driver::DriverIdentity id = seekd::testing::MockIdentity("robot-2");
  id.capabilities = {};
  LoopbackDriver blind(id, sim, nullptr, std::make_shared<VirtualClock>());
  hw::RemoteOptions o;
  o.robot_id = "robot-2";
  o.address = blind.address();
  hw::RemoteRobot remote(o);
  ASSERT_TRUE(remote.WaitReady(5s).ok());
  const auto frame = remote.Capture(In(1s));
  EXPECT_EQ(frame.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(frame.status().message().find("CAPTURE"), std::string::npos);
}

}  // namespace
}  // namespace seekd
