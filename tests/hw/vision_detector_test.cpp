// The image-based detector on the simulator's camera: the object in view is recognised and
// placed on its table, with a photo; what is behind a wall or out of view is not.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "grid_builder.hpp"
#include "seekd/hw/sim/camera.hpp"
#include "seekd/hw/vision.hpp"

namespace seekd::hw {
namespace {

using seekd::testing::GridBuilder;

Deadline Soon() { return std::chrono::steady_clock::now() + std::chrono::seconds(5); }

// Read with seekd's own decoder: OpenCV's imgcodecs loads GDAL, whose own locks ThreadSanitizer
// reports as an inversion (hw_test runs under TSan).
cv::Mat Picture(const std::string& object) {
  std::ifstream in(std::string(SEEKD_DATA_DIR) + "/images/objects/" + object + ".jpg",
                   std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  auto grey = vision::DecodeGrey(bytes.str(), 4'000'000);
  return grey.ok() ? *grey : cv::Mat();
}

struct VisionDetectorTest : ::testing::Test {
  void SetUp() override {
    // OpenCV's own worker threads (TBB) are not instrumented: ThreadSanitizer would report
    // their handing over of buffers as races. Run its functions on the calling thread.
    cv::setNumThreads(0);
    GridBuilder b(8, 4);
    b.Block(4.0, 0, 4.1, 3.0);  // a wall with a gap at the top
    table = b.Table(6.0, 1.0, 7.0, 1.6);
    far_table = b.Table(2.0, 0.5, 3.0, 1.1);
    robot = std::make_shared<SimRobot>(
        SimWorld{b.Build(), {table, far_table}, {{"medicine", {6.5, 1.3}}, {"keys", {2.5, 0.8}}}},
        SimOptions{}, Pose2D{5.0, 1.3, 0}, std::make_shared<VirtualClock>());
    furniture = {{table, 0.7}, {far_table, 0.5}};
    camera = std::make_shared<SimCamera>(robot, furniture, [](const std::string& object) {
      return object == "medicine" || object == "keys" ? Picture(object) : cv::Mat();
    });
    vision::Recogniser r;
    for (const char* name : {"medicine", "keys"}) {
      auto m = r.Model(name, std::string("img-") + name, Picture(name));
      ASSERT_TRUE(m.ok());
      models[name] = std::make_shared<const vision::ObjectModel>(std::move(m).value());
    }
  }
  VisionDetector Detector() {
    return VisionDetector(camera, [this](const std::vector<std::string>& objects) {
      std::vector<std::shared_ptr<const vision::ObjectModel>> out;
      for (const auto& o : objects) {
        if (models.count(o)) out.push_back(models.at(o));
      }
      return Result<std::vector<std::shared_ptr<const vision::ObjectModel>>>(out);
    }, furniture);
  }
  maps::Polygon table, far_table;
  std::shared_ptr<SimRobot> robot;
  std::vector<vision::Surface> furniture;
  std::shared_ptr<SimCamera> camera;
  std::map<std::string, std::shared_ptr<const vision::ObjectModel>> models;
};

TEST_F(VisionDetectorTest, RecognisesTheObjectInViewAndPutsItOnItsTable) {
  auto seen = Detector().Detect({"medicine", "keys"}, 2.0, Soon());
  ASSERT_TRUE(seen.ok()) << seen.status().ToString();
  ASSERT_EQ(seen->size(), 1u);  // the keys are behind the wall
  const Detection& d = seen->front();
  EXPECT_EQ(d.object, "medicine");
  EXPECT_GT(d.confidence, 0.5);
  EXPECT_TRUE(maps::ContainsEvenOdd(table, d.position));
  EXPECT_LT((d.position - Eigen::Vector2d(6.5, 1.3)).norm(), 0.3) << d.position.transpose();
  // The photo: a JPEG within the size bound, showing the scene.
  ASSERT_FALSE(d.snapshot_jpeg.empty());
  EXPECT_LE(d.snapshot_jpeg.size(), 200'000u);
  auto photo = vision::DecodeGrey(d.snapshot_jpeg, 1'000'000);
  ASSERT_TRUE(photo.ok()) << photo.status().ToString();
  EXPECT_EQ(photo->cols, 480);
  // The frame cost the camera's capture time in robot time.
  EXPECT_NEAR(robot->clock()->NowS(), 0.3, 1e-9);
}

TEST_F(VisionDetectorTest, SeesNothingWhenTurnedAwayOrWhenNoTargetHasAPicture) {
  robot->Teleport({5.0, 1.3, M_PI});
  auto seen = Detector().Detect({"medicine"}, 2.0, Soon());
  ASSERT_TRUE(seen.ok());
  EXPECT_TRUE(seen->empty());
  robot->Teleport({5.0, 1.3, 0});
  seen = Detector().Detect({"phone"}, 2.0, Soon());  // no model: nothing to look for
  ASSERT_TRUE(seen.ok());
  EXPECT_TRUE(seen->empty());
}

TEST(VisionDetectorPlacementTest, TakesTheTopThatTheRayMeetsOrTheNearestEdge) {
  const vision::Pinhole k;
  const vision::CameraPose pose = vision::MountedCamera(0, 0, 0, 1.0, 0.35);
  const std::vector<vision::Surface> furniture{
      {{{1.0, -0.5}, {1.6, -0.5}, {1.6, 0.5}, {1.0, 0.5}}, 0.7},
      {{{3.0, -0.5}, {3.6, -0.5}, {3.6, 0.5}, {3.0, 0.5}}, 0.4}};
  const auto on_near = vision::Project(k, pose, {1.3, 0.2, 0.7});
  auto p = PlaceOnFurniture(k, pose, *on_near, furniture);
  ASSERT_TRUE(p);
  EXPECT_LT((*p - Eigen::Vector3d(1.3, 0.2, 0.7)).norm(), 1e-3);
  const auto on_far = vision::Project(k, pose, {3.3, -0.1, 0.4});
  p = PlaceOnFurniture(k, pose, *on_far, furniture);
  EXPECT_LT((*p - Eigen::Vector3d(3.3, -0.1, 0.4)).norm(), 1e-3);
  // Beside the near table at its height: the nearest point of its edge.
  const auto beside = vision::Project(k, pose, {1.3, 0.8, 0.7});
  p = PlaceOnFurniture(k, pose, *beside, furniture);
  EXPECT_LT((*p - Eigen::Vector3d(1.3, 0.5, 0.7)).norm(), 1e-3);
  EXPECT_FALSE(PlaceOnFurniture(k, pose, *on_near, {}));
}

// A shelving unit is a surface per level, one outline at three heights: the ray to an object's
// foot meets its own level first (the levels under it lie farther along the ray, the ones over
// it behind the camera or outside the outline), so the object is placed on its level.
TEST(VisionDetectorPlacementTest, PutsAnObjectOnTheLevelItStandsOn) {
  const vision::Pinhole k;
  const std::vector<Eigen::Vector2d> outline{{1.0, -0.5}, {1.4, -0.5}, {1.4, 0.5}, {1.0, 0.5}};
  const std::vector<vision::Surface> shelves{{outline, 1.1}, {outline, 0.7}, {outline, 0.3}};
  for (const double level : {1.1, 0.7, 0.3}) {
    // A camera 1.4 m up, 0.4 m back from the front, looking down at the level's middle.
    const double pitch = std::atan2(1.4 - level, 0.6);
    const vision::CameraPose pose = vision::MountedCamera(0.6, 0, 0, 1.4, pitch);
    const auto foot = vision::Project(k, pose, {1.2, 0.1, level});
    ASSERT_TRUE(foot);
    const auto p = PlaceOnFurniture(k, pose, *foot, shelves);
    ASSERT_TRUE(p) << level;
    EXPECT_LT((*p - Eigen::Vector3d(1.2, 0.1, level)).norm(), 1e-3) << level;
  }
}

}  // namespace
}  // namespace seekd::hw
