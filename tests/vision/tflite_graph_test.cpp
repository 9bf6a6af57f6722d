#include "seekd/vision/tflite_graph.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "seekd/vision/model_file.hpp"

namespace seekd::vision {
namespace {

const std::filesystem::path kInstalled = SEEKD_MODELS_DIR;

class TfliteGraphTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kInstalled / OidV4Detector().file)) {
      GTEST_SKIP() << "no model in " << kInstalled << ": run scripts/install-models.sh";
    }
    auto model = ReadModel(kInstalled, OidV4Detector());
    ASSERT_TRUE(model.ok()) << model.status().ToString();
    model_ = std::move(model).value();
  }
  ModelFile model_;
};

// The detector's graph as the issue describes it, read from the file: one 300 x 300 RGB input,
// only the six operators named, 1,917 anchors in the outputs.
TEST_F(TfliteGraphTest, ReadsTheDetectorsGraph) {
  auto graph = ReadTfliteGraph(model_.bytes, model_.path.string());
  ASSERT_TRUE(graph.ok()) << graph.status().ToString();
  ASSERT_EQ(graph->inputs.size(), 1u);
  EXPECT_EQ(graph->tensors[graph->inputs[0]].shape, (std::vector<int>{1, 300, 300, 3}));
  EXPECT_EQ(graph->tensors[graph->inputs[0]].type, static_cast<int>(TfliteType::kFloat32));
  std::map<std::string, int> ops;
  for (const auto& op : graph->operators) ++ops[TfliteOpName(op.builtin)];
  std::set<std::string> names;
  for (const auto& [name, n] : ops) names.insert(name);
  EXPECT_EQ(names, (std::set<std::string>{"ADD", "CONCATENATION", "CONV_2D", "DEPTHWISE_CONV_2D",
                                          "DEQUANTIZE", "RESHAPE"}));
  EXPECT_GT(ops["CONV_2D"], 30);
  ASSERT_EQ(graph->outputs.size(), 2u);
  for (int o : graph->outputs) {
    const auto& shape = graph->tensors[o].shape;
    EXPECT_NE(std::find(shape.begin(), shape.end(), 1917), shape.end()) << graph->tensors[o].name;
  }
  // Every convolution's weights are constant data of the size its shape says (fp16: 2 bytes).
  for (const auto& op : graph->operators) {
    if (op.builtin != static_cast<int>(TfliteOp::kDequantize)) continue;
    const auto& w = graph->tensors[op.inputs[0]];
    std::size_t n = 2;
    for (int d : w.shape) n *= static_cast<std::size_t>(d);
    EXPECT_EQ(w.data.size(), n) << w.name;
  }
}

TEST_F(TfliteGraphTest, ATruncatedOrScrambledFlatbufferIsAnErrorNotACrash) {
  const std::span<const std::uint8_t> all(model_.bytes);
  for (std::size_t n : {std::size_t{0}, std::size_t{8}, std::size_t{4096}, all.size() / 2}) {
    auto graph = ReadTfliteGraph(all.first(n), "cut.tflite");
    ASSERT_FALSE(graph.ok()) << n;
    EXPECT_EQ(graph.status().code(), StatusCode::kFailedPrecondition);
    EXPECT_NE(graph.status().message().find("cut.tflite"), std::string::npos);
  }
  std::vector<std::uint8_t> scrambled(model_.bytes.begin(), model_.bytes.begin() + 65536);
  for (std::size_t i = 8; i < scrambled.size(); i += 7) scrambled[i] ^= 0x5a;
  EXPECT_FALSE(ReadTfliteGraph(scrambled, "scrambled.tflite").ok());
}

// Each buffer its own allocation of exactly its size, so that a read past its end is caught by
// AddressSanitizer (the fuzzer found one: the identifier was read from an empty input).
TEST(TfliteGraphHandWrittenTest, InputsTooShortForAHeaderAreRefusedWithoutReadingPastThem) {
  for (std::size_t n = 0; n < 12; ++n) {
    const std::vector<std::uint8_t> bytes(n, 'T');
    auto graph = ReadTfliteGraph(bytes, "short.tflite");
    ASSERT_FALSE(graph.ok()) << n;
    EXPECT_EQ(graph.status().code(), StatusCode::kFailedPrecondition);
  }
}

// A model small enough to write by hand (fuzz/corpus/fuzz_tflite/add-reshape.tflite, made by
// flatc from JSON): the options and constant data land where the format puts them.
TEST(TfliteGraphHandWrittenTest, ReadsAHandWrittenModelsOptionsAndData) {
  std::ifstream in(std::string(SEEKD_SOURCE_DIR) + "/fuzz/corpus/fuzz_tflite/add-reshape.tflite",
                   std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  auto graph = ReadTfliteGraph(bytes, "add-reshape.tflite");
  ASSERT_TRUE(graph.ok()) << graph.status().ToString();
  ASSERT_EQ(graph->tensors.size(), 4u);
  ASSERT_EQ(graph->operators.size(), 2u);
  EXPECT_EQ(graph->operators[0].builtin, static_cast<int>(TfliteOp::kAdd));
  EXPECT_EQ(graph->operators[0].activation, 3);  // RELU6
  EXPECT_EQ(graph->operators[0].inputs, (std::vector<int>{0, 1}));
  EXPECT_EQ(graph->operators[1].builtin, static_cast<int>(TfliteOp::kReshape));
  EXPECT_EQ(graph->operators[1].new_shape, (std::vector<int>{1, 4}));
  ASSERT_EQ(graph->tensors[1].data.size(), 16u);
  float second = 0;
  std::memcpy(&second, graph->tensors[1].data.data() + 4, 4);
  EXPECT_FLOAT_EQ(second, 2.0f);
  EXPECT_TRUE(graph->tensors[0].data.empty());
  EXPECT_EQ(graph->outputs, (std::vector<int>{3}));
}

}  // namespace
}  // namespace seekd::vision
