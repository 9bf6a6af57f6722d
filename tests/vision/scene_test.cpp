// Camera geometry and the renderer: rays and projections agree, and a rendered object is
// recognised where it stands.

#include "seekd/vision/scene.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "seekd/vision/recogniser.hpp"

namespace seekd::vision {
namespace {

cv::Mat Picture(const std::string& name) {
  return cv::imread(std::string(SEEKD_DATA_DIR) + "/images/" + name, cv::IMREAD_GRAYSCALE);
}

TEST(SceneCameraTest, ARayThroughAProjectedPointGoesBackToIt) {
  const Pinhole k;
  const CameraPose pose = MountedCamera(1, 2, 0.7, 1.0, 0.3);
  const Eigen::Vector3d point(2.0, 3.0, 0.6);
  const auto px = Project(k, pose, point);
  ASSERT_TRUE(px);
  const auto hit = HitPlane(pose, Ray(k, pose, *px), 0.6);
  ASSERT_TRUE(hit);
  EXPECT_LT((*hit - point).norm(), 1e-4);
  // Straight ahead is the image centre; behind the camera is nowhere.
  const Eigen::Vector3d ahead =
      pose.position + 2 * Eigen::Vector3d(std::cos(0.3) * std::cos(0.7),
                                          std::cos(0.3) * std::sin(0.7), -std::sin(0.3));
  EXPECT_LT(cv::norm(*Project(k, pose, ahead) - cv::Point2f(320, 240)), 1e-3);
  EXPECT_FALSE(Project(k, pose, pose.position - (ahead - pose.position)));
  // A level camera's ray never meets the floor ahead when it points up.
  const CameraPose level = MountedCamera(0, 0, 0, 1.0, 0);
  EXPECT_FALSE(HitPlane(level, Ray(k, level, {320, 10}), 0.0));
}

TEST(SceneRenderTest, AnObjectOnATableIsRecognisedWhereItStands) {
  const Pinhole k;
  const CameraPose pose = MountedCamera(0, 0, 0, 1.0, 0.25);
  const Surface table{{{1.0, -0.5}, {1.8, -0.5}, {1.8, 0.5}, {1.0, 0.5}}, 0.7};
  const Eigen::Vector3d base(1.3, 0.1, 0.7);
  std::vector<Card> cards{UprightCard(Picture("objects/medicine.jpg"), base, M_PI, 0.25)};
  std::mt19937_64 rng(3);
  const cv::Mat frame = Render(k, pose, {table}, cards, {.blur_sigma_px = 0.8, .noise_sd = 3}, rng);
  ASSERT_EQ(frame.size(), cv::Size(640, 480));

  Recogniser r;
  auto model = r.Model("medicine", "img-1", Picture("objects/medicine.jpg"));
  ASSERT_TRUE(model.ok());
  const auto found = r.Find(frame, {&*model});
  ASSERT_EQ(found.size(), 1u);
  // The outline's bottom edge stands on the table where the card was put.
  const auto bottom = Project(k, pose, base);
  ASSERT_TRUE(bottom);
  const cv::Point2f seen_bottom = (found[0].corners[2] + found[0].corners[3]) / 2;
  EXPECT_LT(cv::norm(seen_bottom - *bottom), 4.0);
}

TEST(SceneRenderTest, APictureSeenFromBehindIsBlank) {
  const Pinhole k;
  const CameraPose pose = MountedCamera(0, 0, 0, 1.0, 0.25);
  std::mt19937_64 rng(3);
  const cv::Mat empty = Render(k, pose, {}, {}, {}, rng);
  // Facing away from the camera (+x is away).
  std::vector<Card> cards{UprightCard(Picture("objects/medicine.jpg"), {1.3, 0, 0.0}, 0, 0.3)};
  const cv::Mat back = Render(k, pose, {}, cards, {}, rng);
  EXPECT_EQ(cv::norm(empty, back, cv::NORM_INF), 0);
  cards = {UprightCard(Picture("objects/medicine.jpg"), {1.3, 0, 0.0}, M_PI, 0.3)};
  EXPECT_GT(cv::norm(empty, Render(k, pose, {}, cards, {}, rng), cv::NORM_INF), 50);
}

}  // namespace
}  // namespace seekd::vision
