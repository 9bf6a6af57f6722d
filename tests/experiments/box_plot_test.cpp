#include "seekd/experiments/box_plot.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "test_support.hpp"

namespace seekd::experiments {
namespace {

TEST(BoxPlotTest, WritesAPngThatDecodes) {
  seekd::testing::TempDir dir;
  const std::string path = (dir.path() / "plot.png").string();
  const std::vector<BoxGroup> groups = {
      {"step-by-step", {210, 250, 262, 270, 300, 320, 500}},  // 500 is an outlier
      {"precomputed-points", {240, 260, 280, 300, 310}},
  };
  ASSERT_EQ(DrawBoxPlot(groups, {"Search duration per strategy", "duration (s)", 640, 480}, path),
            "");
  const cv::Mat image = cv::imread(path);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 480);
  // Something was drawn: not every pixel is white.
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  EXPECT_LT(cv::countNonZero(grey > 250), 640 * 480 * 0.97);
}

TEST(BoxPlotTest, RefusesNothingToPlot) {
  seekd::testing::TempDir dir;
  EXPECT_NE(DrawBoxPlot({}, {}, (dir.path() / "a.png").string()), "");
  EXPECT_NE(DrawBoxPlot({{"empty", {}}}, {}, (dir.path() / "b.png").string()), "");
}

}  // namespace
}  // namespace seekd::experiments
