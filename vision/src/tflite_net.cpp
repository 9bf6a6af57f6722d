#include "seekd/vision/tflite_net.hpp"

#include <map>
#include <set>

namespace seekd::vision {

namespace {

constexpr int kNhwcFromNchw[] = {0, 2, 3, 1};  // Permute's order; also TFLite axis -> OpenCV axis

// A tensor's constant data as a float Mat of its shape (fp16 widened).
Result<cv::Mat> ConstantOf(const TfliteTensor& t) {
  std::vector<int> shape(t.shape.begin(), t.shape.end());
  std::size_t n = 1;
  for (int d : shape) n *= static_cast<std::size_t>(std::max(d, 0));
  const int depth = t.type == static_cast<int>(TfliteType::kFloat16) ? CV_16F : CV_32F;
  const std::size_t width = depth == CV_16F ? 2 : 4;
  if (t.type != static_cast<int>(TfliteType::kFloat16) &&
      t.type != static_cast<int>(TfliteType::kFloat32)) {
    return Status::FailedPrecondition("tensor '" + t.name + "' is not float");
  }
  if (t.data.size() != n * width || shape.empty()) {
    return Status::FailedPrecondition("tensor '" + t.name + "' has " +
                                      std::to_string(t.data.size()) + " bytes of data, not " +
                                      std::to_string(n * width));
  }
  const cv::Mat view(static_cast<int>(shape.size()), shape.data(), depth,
                     const_cast<std::uint8_t*>(t.data.data()));
  cv::Mat out;
  view.convertTo(out, CV_32F);
  return out;
}

// TFLite's convolution weights (OHWI; depthwise 1HWC) in OpenCV's order (OIHW; depthwise C1HW).
cv::Mat ToOihw(const cv::Mat& w, bool depthwise) {
  const int o_n = depthwise ? w.size[3] : w.size[0], h_n = w.size[1], w_n = w.size[2];
  const int i_n = depthwise ? 1 : w.size[3];
  const int size[] = {o_n, i_n, h_n, w_n};
  cv::Mat out(4, size, CV_32F);
  const float* src = w.ptr<float>();
  float* dst = out.ptr<float>();
  for (int o = 0; o < o_n; ++o)
    for (int i = 0; i < i_n; ++i)
      for (int y = 0; y < h_n; ++y)
        for (int x = 0; x < w_n; ++x) {
          const std::size_t at = (static_cast<std::size_t>(y) * w_n + x);
          const std::size_t from = depthwise ? at * o_n + o : (o * static_cast<std::size_t>(h_n * w_n) + at) * i_n + i;
          dst[((static_cast<std::size_t>(o) * i_n + i) * h_n + y) * w_n + x] = src[from];
        }
  return out;
}

class Builder {
 public:
  Builder(const TfliteGraph& graph, std::string what) : g_(graph), what_(std::move(what)) {}

  Result<TfliteNet> Build() {
    if (g_.inputs.size() != 1) return Fail("has " + std::to_string(g_.inputs.size()) + " inputs, not 1");
    out_.net.setInputsNames({"input"});
    made_[g_.inputs[0]] = {0, 0};
    nchw_.insert(g_.inputs[0]);
    for (std::size_t i = 0; i < g_.operators.size(); ++i) {
      SEEKD_RETURN_IF_ERROR(Add(g_.operators[i], "op" + std::to_string(i)));
    }
    for (int t : g_.outputs) {
      auto it = made_.find(t);
      if (it == made_.end()) return Fail("no operator makes its output " + std::to_string(t));
      out_.outputs.push_back(out_.net.getLayerNames()[it->second.first - 1]);
    }
    return std::move(out_);
  }

 private:
  Status Fail(const std::string& why) const {
    return Status::FailedPrecondition(what_ + " cannot run in seekd: it " + why);
  }

  Status Add(const TfliteOperator& op, const std::string& name) {
    switch (static_cast<TfliteOp>(op.builtin)) {
      case TfliteOp::kConv2D: return Convolution(op, name, false);
      case TfliteOp::kDepthwiseConv2D: return Convolution(op, name, true);
      case TfliteOp::kAdd: return Sum(op, name);
      case TfliteOp::kReshape: return Reshape(op, name);
      case TfliteOp::kConcatenation: return Concat(op, name);
      case TfliteOp::kDequantize: return Dequantize(op);
      default: return Fail("uses the operator " + TfliteOpName(op.builtin) + ", which seekd does not run");
    }
  }

  Result<cv::Mat> Constant(int t) {
    if (auto it = constants_.find(t); it != constants_.end()) return it->second;
    if (t < 0 || g_.tensors[t].data.empty()) {
      return Fail("takes tensor " + std::to_string(t) + " as weights, which is not constant");
    }
    auto m = ConstantOf(g_.tensors[t]);
    if (!m.ok()) return Fail("has " + m.status().message());
    return m;
  }

  Status Connect(int tensor, int layer, int input) {
    auto it = made_.find(tensor);
    if (it == made_.end()) return Fail("uses tensor " + std::to_string(tensor) + " before it is made");
    out_.net.connect(it->second.first, it->second.second, layer, input);
    return Status::Ok();
  }

  // The fused activation after `layer`; the layer that then gives the result.
  int Activation(int layer, int activation, const std::string& name) {
    if (activation == 0) return layer;
    cv::dnn::LayerParams p;
    p.set("min_value", 0.0f);
    p.set("max_value", activation == 3 ? 6.0f : 3.4e38f);  // RELU6, else RELU
    const int id = out_.net.addLayer(name + "_relu", "ReLU6", p);
    out_.net.connect(layer, 0, id, 0);
    return id;
  }

  Status Convolution(const TfliteOperator& op, const std::string& name, bool depthwise) {
    if (op.inputs.size() < 3) return Fail("has a convolution without its bias");
    SEEKD_ASSIGN_OR_RETURN(auto w, Constant(op.inputs[1]));
    SEEKD_ASSIGN_OR_RETURN(auto b, Constant(op.inputs[2]));
    if (w.dims != 4) return Fail("has convolution weights of rank " + std::to_string(w.dims));
    const cv::Mat oihw = ToOihw(w, depthwise);
    cv::dnn::LayerParams p;
    p.set("kernel_h", oihw.size[2]), p.set("kernel_w", oihw.size[3]);
    p.set("stride_h", op.stride_h), p.set("stride_w", op.stride_w);
    p.set("dilation_h", op.dilation_h), p.set("dilation_w", op.dilation_w);
    p.set("num_output", oihw.size[0]), p.set("bias_term", true);
    p.set("pad_mode", op.padding == 0 ? "SAME" : "VALID");
    if (depthwise) p.set("group", oihw.size[0] / std::max(1, op.depth_multiplier));
    p.blobs = {oihw, b.reshape(1, 1)};
    const int id = out_.net.addLayer(name, "Convolution", p);
    SEEKD_RETURN_IF_ERROR(Connect(op.inputs[0], id, 0));
    made_[op.outputs[0]] = {Activation(id, op.activation, name), 0};
    nchw_.insert(op.outputs[0]);
    return Status::Ok();
  }

  Status Sum(const TfliteOperator& op, const std::string& name) {
    if (op.inputs.size() != 2) return Fail("has an ADD of " + std::to_string(op.inputs.size()) + " inputs");
    cv::dnn::LayerParams p;
    p.set("operation", "sum");
    const int id = out_.net.addLayer(name, "Eltwise", p);
    for (int k = 0; k < 2; ++k) SEEKD_RETURN_IF_ERROR(Connect(op.inputs[k], id, k));
    made_[op.outputs[0]] = {Activation(id, op.activation, name), 0};
    if (nchw_.count(op.inputs[0])) nchw_.insert(op.outputs[0]);
    return Status::Ok();
  }

  // A feature map in TFLite's order (NHWC), for operators that index its elements.
  Result<std::pair<int, int>> InTfliteOrder(int tensor, const std::string& name) {
    auto it = made_.find(tensor);
    if (it == made_.end()) return Fail("uses tensor " + std::to_string(tensor) + " before it is made");
    if (!nchw_.count(tensor)) return it->second;
    cv::dnn::LayerParams p;
    p.set("order", cv::dnn::DictValue::arrayInt(kNhwcFromNchw, 4));
    const int id = out_.net.addLayer(name, "Permute", p);
    out_.net.connect(it->second.first, it->second.second, id, 0);
    return std::pair<int, int>{id, 0};
  }

  Status Reshape(const TfliteOperator& op, const std::string& name) {
    SEEKD_ASSIGN_OR_RETURN(auto from, InTfliteOrder(op.inputs[0], name + "_nhwc"));
    const std::vector<int>& shape = g_.tensors[op.outputs[0]].shape;
    cv::dnn::LayerParams p;
    p.set("dim", cv::dnn::DictValue::arrayInt(shape.data(), static_cast<int>(shape.size())));
    const int id = out_.net.addLayer(name, "Reshape", p);
    out_.net.connect(from.first, from.second, id, 0);
    made_[op.outputs[0]] = {id, 0};
    return Status::Ok();
  }

  Status Concat(const TfliteOperator& op, const std::string& name) {
    const int rank = static_cast<int>(g_.tensors[op.outputs[0]].shape.size());
    int axis = op.axis < 0 ? op.axis + rank : op.axis;
    const bool nchw = nchw_.count(op.inputs[0]) > 0 && rank == 4;
    if (nchw) axis = kNhwcFromNchw[axis];
    cv::dnn::LayerParams p;
    p.set("axis", axis);
    const int id = out_.net.addLayer(name, "Concat", p);
    for (std::size_t k = 0; k < op.inputs.size(); ++k) {
      SEEKD_RETURN_IF_ERROR(Connect(op.inputs[k], id, static_cast<int>(k)));
    }
    made_[op.outputs[0]] = {Activation(id, op.activation, name), 0};
    if (nchw) nchw_.insert(op.outputs[0]);
    return Status::Ok();
  }

  Status Dequantize(const TfliteOperator& op) {
    SEEKD_ASSIGN_OR_RETURN(auto m, Constant(op.inputs[0]));
    constants_[op.outputs[0]] = m;
    return Status::Ok();
  }

  const TfliteGraph& g_;
  std::string what_;
  TfliteNet out_;
  std::map<int, std::pair<int, int>> made_;  // tensor -> (layer, output)
  std::set<int> nchw_;                       // feature maps held in OpenCV's order
  std::map<int, cv::Mat> constants_;         // folded DEQUANTIZE outputs
};

}  // namespace

Result<TfliteNet> BuildNet(const TfliteGraph& graph, const std::string& what) {
  return Builder(graph, what).Build();
}

}  // namespace seekd::vision
