// The recogniser on OpenCV's own box / box-in-scene pair, on rendered frames, and on bad input.

#include "seekd/vision/recogniser.hpp"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace seekd::vision {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

cv::Mat Grey(const std::string& name) {
  auto m = DecodeGrey(Slurp(std::string(SEEKD_DATA_DIR) + "/images/" + name), 4'000'000);
  EXPECT_TRUE(m.ok()) << m.status().ToString();
  return m.ok() ? *m : cv::Mat();
}

// The one corner of the box that is in view in box_in_scene.png (the top left), read off the
// picture by hand to +-1 px; the others are hidden under the rice box and the bag, so nothing
// but a detector could say where they are, and a detector's answer is no ground truth.
const cv::Point2f kVisibleBoxCorner{118.5, 161};

class RecogniserBoxTest : public ::testing::TestWithParam<FeatureKind> {};

TEST_P(RecogniserBoxTest, FindsTheBoxWithItsVisibleCornerInPlace) {
  Recogniser r({.features = GetParam()});
  auto model = r.Model("box", "img-1", Grey("box.png"));
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  const auto found = r.Find(Grey("box_in_scene.png"), {&*model});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].object, "box");
  EXPECT_GT(found[0].confidence, 0.5);
  // ORB's keypoints are coarser (FAST corners on a 1.2x pyramid).
  const double tolerance = GetParam() == FeatureKind::kOrb ? 5 : 3;
  EXPECT_LT(cv::norm(found[0].corners[0] - kVisibleBoxCorner), tolerance)
      << "top-left corner at " << found[0].corners[0];
}

// Graffiti 1 and 3 of the Oxford affine-covariant regions set (Mikolajczyk and Schmid), a wall
// seen from 40 degrees apart, with the ground-truth homography published with the data set
// (H1to3p, as OpenCV's samples ship it): the outline of image 1 is found in image 3 where that
// homography puts it. SIFT is the feature made for this; ORB and AKAZE
// are not asked to match a 40-degree turn.
TEST(RecogniserTest, FindsTheGraffitiWallWhereThePublishedHomographyPutsIt) {
  cv::FileStorage file(std::string(SEEKD_DATA_DIR) + "/images/graf-H1to3p.xml",
                       cv::FileStorage::READ);
  ASSERT_TRUE(file.isOpened());
  cv::Mat h13;
  file["H13"] >> h13;
  ASSERT_EQ(h13.size(), cv::Size(3, 3));
  const cv::Mat wall = Grey("graf1.png");
  Recogniser r;
  auto model = r.Model("graffiti", "img-1", wall);
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  const auto found = r.Find(Grey("graf3.png"), {&*model});
  ASSERT_EQ(found.size(), 1u);
  const float w = static_cast<float>(wall.cols), ht = static_cast<float>(wall.rows);
  std::vector<cv::Point2f> truth;
  cv::perspectiveTransform(
      std::vector<cv::Point2f>{{0, 0}, {w, 0}, {w, ht}, {0, ht}, {w / 2, ht / 2}}, truth, h13);
  // The centre to 2 px; the corners, where a homography's error is largest (each is a corner of
  // an 800 x 640 picture that the model learnt at half size), to 1 % of its 1,024 px diagonal.
  EXPECT_LT(cv::norm(found[0].centre - truth[4]), 2.0)
      << "centre at " << found[0].centre << ", published " << truth[4];
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(cv::norm(found[0].corners[i] - truth[i]), 10.0)
        << "corner " << i << " at " << found[0].corners[i] << ", published " << truth[i];
  }
}

// The box warped into the scene by a known homography: its outline is found on the true
// corners to within 3 px (ORB's coarser keypoints: 8 px).
TEST_P(RecogniserBoxTest, FindsAWarpedBoxOnItsKnownCorners) {
  Recogniser r({.features = GetParam()});
  const cv::Mat box = Grey("box.png");
  cv::Mat scene = Grey("box_in_scene.png");
  const std::vector<cv::Point2f> from{{0, 0}, {324, 0}, {324, 223}, {0, 223}};
  const std::vector<cv::Point2f> to{{250, 20}, {420, 60}, {400, 190}, {240, 150}};
  cv::warpPerspective(box, scene, cv::getPerspectiveTransform(from, to), scene.size(),
                      cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  auto model = r.Model("box", "img-1", box);
  ASSERT_TRUE(model.ok());
  const auto found = r.Find(scene, {&*model});
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found[0].object, "box");
  const double tolerance = GetParam() == FeatureKind::kOrb ? 8 : 3;
  for (int i = 0; i < 4; ++i) EXPECT_LT(cv::norm(found[0].corners[i] - to[i]), tolerance) << i;
}

TEST_P(RecogniserBoxTest, DoesNotFindAnotherObjectInTheScene) {
  Recogniser r({.features = GetParam()});
  auto model = r.Model("cup", "img-2", Grey("objects/cup.jpg"));
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  EXPECT_TRUE(r.Find(Grey("box_in_scene.png"), {&*model}).empty());
}

INSTANTIATE_TEST_SUITE_P(Features, RecogniserBoxTest,
                         ::testing::Values(FeatureKind::kSift, FeatureKind::kOrb,
                                           FeatureKind::kAkaze),
                         [](const auto& info) { return std::string(FeatureKindName(info.param)); });

TEST(RecogniserTest, RefusesAnImageWithoutFeatures) {
  const cv::Mat white(200, 200, CV_8U, cv::Scalar(255));
  auto model = Recogniser().Model("blank", "img-3", white);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(model.status().message().find("features"), std::string::npos);
}

TEST(RecogniserDecodeTest, RefusesWhatIsNotAnImage) {
  EXPECT_EQ(DecodeGrey("", 100).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeGrey("GIF89a....", 100).status().code(), StatusCode::kInvalidArgument);
  std::string png = Slurp(std::string(SEEKD_DATA_DIR) + "/images/box.png");
  png.resize(png.size() / 3);  // truncated
  png.replace(100, 400, 400, '\x11');  // and scrambled
  EXPECT_EQ(DecodeGrey(png, 4'000'000).status().code(), StatusCode::kInvalidArgument);
}

TEST(RecogniserDecodeTest, RefusesAHugeImageByItsHeader) {
  std::string png = Slurp(std::string(SEEKD_DATA_DIR) + "/images/box.png");
  ASSERT_TRUE(DecodeGrey(png, 100'000).ok());  // 324 x 223
  auto small = DecodeGrey(png, 50'000);
  ASSERT_FALSE(small.ok());
  EXPECT_NE(small.status().message().find("324x223"), std::string::npos) << small.status().ToString();
  // A header claiming 60000 x 60000 is refused before anything is decoded.
  png[16] = 0, png[17] = 0, png[18] = '\xea', png[19] = '\x60';
  png[20] = 0, png[21] = 0, png[22] = '\xea', png[23] = '\x60';
  auto huge = DecodeGrey(png, 4'000'000);
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.status().message().find("60000x60000"), std::string::npos);
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", Grey("box.png"), jpeg);
  EXPECT_FALSE(DecodeGrey(std::string(jpeg.begin(), jpeg.end()), 50'000).ok());
}

TEST(RecogniserOutlineTest, RefusesTwistedAndNeedleShapes) {
  EXPECT_TRUE(PlausibleOutline({{{0, 0}, {100, 10}, {95, 90}, {5, 80}}}, 300));
  EXPECT_FALSE(PlausibleOutline({{{0, 0}, {100, 100}, {100, 0}, {0, 100}}}, 300));  // twisted
  EXPECT_FALSE(PlausibleOutline({{{0, 0}, {100, 0}, {100, 2}, {0, 2}}}, 300));      // needle
  EXPECT_FALSE(PlausibleOutline({{{0, 0}, {100, 0}, {52, 40}, {48, 40}}}, 300));    // 25x
}

}  // namespace
}  // namespace seekd::vision
