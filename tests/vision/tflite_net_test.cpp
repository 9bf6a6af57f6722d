#include "seekd/vision/tflite_net.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "seekd/vision/model_file.hpp"

namespace seekd::vision {
namespace {

const std::filesystem::path kInstalled = SEEKD_MODELS_DIR;

// The highest probability each class reaches over all anchors (a sigmoid of the scores).
std::vector<double> BestPerClass(const cv::Mat& scores) {
  std::vector<double> best(static_cast<std::size_t>(scores.size[2]), 0);
  for (int a = 0; a < scores.size[1]; ++a) {
    const float* row = scores.ptr<float>(0, a);
    for (int c = 0; c < scores.size[2]; ++c) {
      best[c] = std::max(best[c], 1 / (1 + std::exp(-static_cast<double>(row[c]))));
    }
  }
  return best;
}

// darknet's dog.jpg holds a dog, a bicycle and a car (a pickup truck) and nothing else of the
// model's classes: the network built from the TFLite graph must rank exactly those three first.
// A weight laid out in the wrong order, a padding off by one or a lost activation gives noise.
TEST(TfliteNetTest, TheDetectorSeesTheDogTheBicycleAndTheCarInDarknetsPhoto) {
  if (!std::filesystem::exists(kInstalled / OidV4Detector().file)) {
    GTEST_SKIP() << "no model in " << kInstalled << ": run scripts/install-models.sh";
  }
  auto model = ReadModel(kInstalled, OidV4Detector());
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  auto graph = ReadTfliteGraph(model->bytes, model->path.string());
  ASSERT_TRUE(graph.ok()) << graph.status().ToString();
  auto net = BuildNet(*graph, model->path.string());
  ASSERT_TRUE(net.ok()) << net.status().ToString();
  const cv::Mat photo = cv::imread(std::string(SEEKD_DATA_DIR) + "/images/categories/dog.jpg");
  ASSERT_FALSE(photo.empty());
  // The model's input: 300 x 300 RGB scaled to [-1, 1].
  net->net.setInput(cv::dnn::blobFromImage(photo, 1 / 127.5, {300, 300}, {127.5, 127.5, 127.5},
                                           true, false));
  std::vector<cv::Mat> out;
  net->net.forward(out, std::vector<cv::String>(net->outputs.begin(), net->outputs.end()));
  ASSERT_EQ(out.size(), 2u);
  const cv::Mat& scores = out[0].size[2] == 24 ? out[0] : out[1];
  const cv::Mat& boxes = out[0].size[2] == 24 ? out[1] : out[0];
  ASSERT_EQ(scores.dims, 3);
  EXPECT_EQ(scores.size[1], 1917);
  EXPECT_EQ(boxes.size[2], 4);
  const auto best = BestPerClass(scores);
  std::vector<std::pair<double, std::string>> ranked;
  for (std::size_t c = 1; c < best.size(); ++c) ranked.emplace_back(best[c], model->labels[c]);
  std::sort(ranked.rbegin(), ranked.rend());
  std::set<std::string> top{ranked[0].second, ranked[1].second, ranked[2].second};
  EXPECT_EQ(top, (std::set<std::string>{"Dog", "Bicycle", "Car"}))
      << ranked[0].second << " " << ranked[0].first << ", " << ranked[1].second << " "
      << ranked[1].first << ", " << ranked[2].second << " " << ranked[2].first << ", next "
      << ranked[3].second << " " << ranked[3].first;
  EXPECT_GT(ranked[2].first, 0.5);
  EXPECT_LT(ranked[3].first, 0.45);
}

TEST(TfliteNetTest, AnOperatorSeekdDoesNotRunIsNamed) {
  TfliteGraph graph;
  graph.tensors.resize(2);
  graph.inputs = {0};
  graph.outputs = {1};
  TfliteOperator softmax;
  softmax.builtin = 25;
  softmax.inputs = {0};
  softmax.outputs = {1};
  graph.operators = {softmax};
  auto net = BuildNet(graph, "other.tflite");
  ASSERT_FALSE(net.ok());
  EXPECT_EQ(net.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(net.status().message().find("other.tflite"), std::string::npos);
  EXPECT_NE(net.status().message().find("builtin 25"), std::string::npos);
}

}  // namespace
}  // namespace seekd::vision
