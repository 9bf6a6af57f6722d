#pragma once
// An OpenCV network (cv::dnn::Net) built from a TFLite graph: OpenCV 4.6 reads ONNX, Caffe and
// TensorFlow models but not TFLite, so the graph's operators become OpenCV layers one by one.
// Runs the operators of seekd's category detector: CONV_2D, DEPTHWISE_CONV_2D (with fused RELU
// or RELU6), ADD, RESHAPE, CONCATENATION, and DEQUANTIZE of constant fp16 weights (folded into
// fp32 weights at build time). TFLite computes in NHWC and OpenCV in NCHW: feature maps stay
// NCHW inside the network and are turned to NHWC where a RESHAPE or CONCATENATION needs
// TFLite's order, so outputs come out as TFLite would give them.

#include <string>
#include <vector>

#include <opencv2/dnn.hpp>

#include "seekd/core/status.hpp"
#include "seekd/vision/tflite_graph.hpp"

namespace seekd::vision {

struct TfliteNet {
  cv::dnn::Net net;                  // its one input takes an NCHW float blob
  std::vector<std::string> outputs;  // the layers giving the graph's outputs, in its order
};

// FAILED_PRECONDITION naming `what` for an operator seekd cannot run (naming it), weights that
// are not constant, or a tensor used before any operator makes it.
Result<TfliteNet> BuildNet(const TfliteGraph& graph, const std::string& what);

}  // namespace seekd::vision
