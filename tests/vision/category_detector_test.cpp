#include "seekd/vision/category_detector.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace seekd::vision {
namespace {

const std::filesystem::path kInstalled = SEEKD_MODELS_DIR;

class CategoryDetectorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(kInstalled / OidV4Detector().file)) return;
    auto d = CategoryDetector::Load(kInstalled);
    ASSERT_TRUE(d.ok()) << d.status().ToString();
    detector_ = std::move(d).value().release();
  }
  static void TearDownTestSuite() {
    delete detector_;
    detector_ = nullptr;
  }
  void SetUp() override {
    if (detector_ == nullptr) {
      GTEST_SKIP() << "no model in " << kInstalled << ": run scripts/install-models.sh";
    }
  }
  static std::set<std::string> Labels(const std::vector<CategoryBox>& boxes) {
    std::set<std::string> out;
    for (const auto& b : boxes) out.insert(detector_->labels()[b.label]);
    return out;
  }
  static cv::Mat Dog() {
    return cv::imread(std::string(SEEKD_DATA_DIR) + "/images/categories/dog.jpg");
  }
  static CategoryDetector* detector_;
};
CategoryDetector* CategoryDetectorTest::detector_ = nullptr;

TEST_F(CategoryDetectorTest, FindsTheDogTheBicycleAndTheCarAndTheirBoxesAreInTheFrame) {
  const cv::Mat photo = Dog();
  auto boxes = detector_->Detect(photo);
  ASSERT_TRUE(boxes.ok()) << boxes.status().ToString();
  EXPECT_EQ(Labels(*boxes), (std::set<std::string>{"Dog", "Bicycle", "Car"}));
  for (const auto& b : *boxes) {
    EXPECT_GE(b.score, SsdDecodeOptions{}.min_score);
    // Boxes are in the frame's pixels (768 x 576), not the model's 300 x 300.
    EXPECT_GT(b.box.br().x, 300) << detector_->labels()[b.label];
    EXPECT_LT(b.box.x, photo.cols);
  }
}

TEST_F(CategoryDetectorTest, AGreyFrameIsSeenAsWellAsItCanBe) {
  cv::Mat grey;
  cv::cvtColor(Dog(), grey, cv::COLOR_BGR2GRAY);
  auto boxes = detector_->Detect(grey);
  ASSERT_TRUE(boxes.ok()) << boxes.status().ToString();
  EXPECT_TRUE(Labels(*boxes).count("Dog")) << "the dog, without its colours";
}

TEST_F(CategoryDetectorTest, AFrameItCannotReadIsRefusedWithTheReason) {
  for (const cv::Mat& bad : {cv::Mat(), cv::Mat(10, 10, CV_32FC3, cv::Scalar(0)),
                             cv::Mat(10, 10, CV_8UC4, cv::Scalar(0))}) {
    auto boxes = detector_->Detect(bad);
    ASSERT_FALSE(boxes.ok());
    EXPECT_EQ(boxes.status().code(), StatusCode::kInvalidArgument);
  }
  // A frame of one pixel is read; there is nothing in it.
  auto tiny = detector_->Detect(cv::Mat(1, 1, CV_8UC3, cv::Scalar(90, 120, 200)));
  ASSERT_TRUE(tiny.ok());
  EXPECT_TRUE(tiny->empty());
}

TEST(CategoryDetectorTilesTest, CoverTheFrameEdgeToEdgeAndOverlapByAQuarter) {
  const auto tiles = CategoryDetector::Tiles({768, 576}, 2);
  ASSERT_EQ(tiles.size(), 4U);
  EXPECT_EQ(tiles[0], cv::Rect(0, 0, 480, 360));
  EXPECT_EQ(tiles[1], cv::Rect(288, 0, 480, 360));
  EXPECT_EQ(tiles[3].br(), cv::Point(768, 576));
  const auto three = CategoryDetector::Tiles({900, 300}, 3);
  ASSERT_EQ(three.size(), 9U);
  EXPECT_EQ(three[1].x, (900 - 375) / 2);
  EXPECT_EQ(three[8].br(), cv::Point(900, 300));
}

TEST_F(CategoryDetectorTest, TiledTheDogIsFoundOnceInTheFramesPixels) {
  const cv::Mat photo = Dog();
  auto boxes = detector_->Detect(photo, 2);
  ASSERT_TRUE(boxes.ok()) << boxes.status().ToString();
  int dogs = 0;
  for (const auto& b : *boxes) {
    if (detector_->labels()[b.label] != "Dog") continue;
    ++dogs;
    // The dog sits at (132, 222, 176, 318) in study.json: the merged box is the whole dog, not a
    // tile's part of it.
    EXPECT_GT((b.box & cv::Rect2d(132, 222, 176, 318)).area(), 0.5 * 176 * 318);
  }
  EXPECT_EQ(dogs, 1);
  for (int bad : {0, CategoryDetector::kMaxTiles + 1}) {
    auto refused = detector_->Detect(photo, bad);
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(refused.status().message().find("tiles must be 1"), std::string::npos);
  }
}

TEST_F(CategoryDetectorTest, CallsFromTwoThreadsGiveTheSameBoxes) {
  const cv::Mat photo = Dog();
  auto alone = detector_->Detect(photo);
  ASSERT_TRUE(alone.ok());
  std::vector<CategoryBox> a, b;
  std::thread t1([&] { a = *detector_->Detect(photo); });
  std::thread t2([&] { b = *detector_->Detect(photo); });
  t1.join();
  t2.join();
  ASSERT_EQ(a.size(), alone->size());
  ASSERT_EQ(b.size(), alone->size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].label, (*alone)[i].label);
    EXPECT_DOUBLE_EQ(b[i].score, (*alone)[i].score);
  }
}

TEST(CategoryDetectorLoadTest, WithoutTheModelSaysWhereItLooked) {
  auto d = CategoryDetector::Load("/nonexistent/models");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), StatusCode::kNotFound);
  EXPECT_NE(d.status().message().find("/nonexistent/models"), std::string::npos);
}

}  // namespace
}  // namespace seekd::vision
