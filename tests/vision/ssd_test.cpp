#include "seekd/vision/ssd.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>

#include "seekd/vision/model_file.hpp"
#include "seekd/vision/tflite_net.hpp"

namespace seekd::vision {
namespace {

const std::filesystem::path kInstalled = SEEKD_MODELS_DIR;

TEST(SsdAnchorsTest, OneAnchorPerOutputOfTheDetectorInItsLayout) {
  const auto anchors = SsdAnchors();
  // 19 x 19 cells with 3 anchors, then 10, 5, 3, 2 and 1 cells a side with 6.
  ASSERT_EQ(anchors.size(), 1917u);
  // The first: the lowest layer's small square (scale 0.1) in the top left cell.
  EXPECT_NEAR(anchors[0].x, 0.5 / 19, 1e-6);
  EXPECT_NEAR(anchors[0].y, 0.5 / 19, 1e-6);
  EXPECT_NEAR(anchors[0].w, 0.1, 1e-6);
  EXPECT_NEAR(anchors[0].h, 0.1, 1e-6);
  // The second: aspect ratio 2 at the layer's scale 0.2: wider than high by 2.
  EXPECT_NEAR(anchors[1].w / anchors[1].h, 2.0, 1e-5);
  EXPECT_NEAR(anchors[1].w * anchors[1].h, 0.2 * 0.2, 1e-6);
  // The last: the one-cell layer's anchor between scale 0.95 and 1.
  EXPECT_NEAR(anchors.back().x, 0.5, 1e-6);
  EXPECT_NEAR(anchors.back().w, std::sqrt(0.95), 1e-5);
}

double Iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  return inter / (a.area() + b.area() - inter);
}

// Boxes written down by looking at darknet's dog.jpg (768 x 576): the dog, the bicycle and the
// pickup truck behind them, each found with the right label at IoU >= 0.5.
TEST(SsdDecodeTest, FindsEachObjectInDarknetsPhotoWhereItIs) {
  if (!std::filesystem::exists(kInstalled / OidV4Detector().file)) {
    GTEST_SKIP() << "no model in " << kInstalled << ": run scripts/install-models.sh";
  }
  auto model = ReadModel(kInstalled, OidV4Detector());
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  auto graph = ReadTfliteGraph(model->bytes, model->path.string());
  ASSERT_TRUE(graph.ok());
  auto net = BuildNet(*graph, model->path.string());
  ASSERT_TRUE(net.ok()) << net.status().ToString();
  const cv::Mat photo = cv::imread(std::string(SEEKD_DATA_DIR) + "/images/categories/dog.jpg");
  ASSERT_EQ(photo.size(), cv::Size(768, 576));
  net->net.setInput(cv::dnn::blobFromImage(photo, 1 / 127.5, {300, 300}, {127.5, 127.5, 127.5},
                                           true, false));
  std::vector<cv::Mat> out;
  net->net.forward(out, std::vector<cv::String>(net->outputs.begin(), net->outputs.end()));
  ASSERT_EQ(out.size(), 2u);
  const bool scores_first = out[0].size[2] == 24;
  const auto found = DecodeSsd(scores_first ? out[1] : out[0], scores_first ? out[0] : out[1],
                               SsdAnchors(), photo.size());
  const std::map<std::string, cv::Rect2d> truth{
      {"Dog", {132, 222, 176, 318}}, {"Bicycle", {125, 135, 442, 285}}, {"Car", {465, 75, 230, 95}}};
  std::string all;
  for (const auto& f : found) {
    all += model->labels[f.label] + " " + std::to_string(f.score) + " [" +
           std::to_string(f.box.x) + ", " + std::to_string(f.box.y) + ", " +
           std::to_string(f.box.width) + ", " + std::to_string(f.box.height) + "]; ";
  }
  for (const auto& [label, box] : truth) {
    double best = 0;
    for (const auto& f : found)
      if (model->labels[f.label] == label) best = std::max(best, Iou(f.box, box));
    EXPECT_GE(best, 0.5) << label << ": " << all;
  }
  EXPECT_EQ(found.size(), 3u) << all;  // nothing else in the photo is of the model's classes
}

}  // namespace
}  // namespace seekd::vision
