#pragma once
// A TensorFlow Lite model's graph as plain data: its tensors (shape, type, constant data), its
// operators in execution order (the builtin code, the tensors in and out, the options seekd's
// detector needs) and the graph's inputs and outputs. Read from the flatbuffer only after the
// flatbuffers verifier has checked every offset in it: a corrupt file is an error, never a read
// out of bounds.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"

namespace seekd::vision {

// TensorFlow Lite's builtin operator codes that seekd knows by name.
enum class TfliteOp : int {
  kAdd = 0,
  kConcatenation = 2,
  kConv2D = 3,
  kDepthwiseConv2D = 4,
  kDequantize = 6,
  kLogistic = 14,
  kReshape = 22,
};
// "CONV_2D" for the known ones, "builtin 40" for others.
std::string TfliteOpName(int builtin);

enum class TfliteType : int { kFloat32 = 0, kFloat16 = 1, kInt32 = 2, kUint8 = 3 };

struct TfliteTensor {
  std::string name;
  std::vector<int> shape;
  int type = 0;                         // TfliteType, or another of the format's codes
  std::span<const std::uint8_t> data;   // constant data, in the model's bytes; empty if computed
};

struct TfliteOperator {
  int builtin = -1;  // TfliteOp, or another code; -1 for a custom operator
  std::vector<int> inputs, outputs;  // tensor indices; -1 for an optional input left out
  // Options of the operators seekd runs (the format's defaults where absent).
  int padding = 0;  // 0 SAME, 1 VALID
  int stride_w = 1, stride_h = 1, dilation_w = 1, dilation_h = 1, depth_multiplier = 1;
  int activation = 0;  // 0 none, 1 RELU, 3 RELU6, ...
  int axis = 0;        // CONCATENATION
  std::vector<int> new_shape;  // RESHAPE
};

struct TfliteGraph {
  std::vector<TfliteTensor> tensors;
  std::vector<TfliteOperator> operators;
  std::vector<int> inputs, outputs;
};

// The first subgraph of the flatbuffer in `bytes`, whose spans point into `bytes` (keep it
// alive). FAILED_PRECONDITION naming `what` when the bytes do not verify as a TFLite model or an
// index in them points nowhere.
Result<TfliteGraph> ReadTfliteGraph(std::span<const std::uint8_t> bytes, const std::string& what);

}  // namespace seekd::vision
