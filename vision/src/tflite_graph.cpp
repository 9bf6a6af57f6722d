#include "seekd/vision/tflite_graph.hpp"

#include <algorithm>

#include "tflite_subset_generated.h"

namespace seekd::vision {

namespace {

namespace fb = seekd::tflite;

template <typename T>
std::vector<int> Ints(const flatbuffers::Vector<T>* v) {
  if (v == nullptr) return {};
  return std::vector<int>(v->begin(), v->end());
}

Status Broken(const std::string& what, const std::string& why) {
  return Status::FailedPrecondition(what + " is not a usable TFLite model: " + why);
}

void ReadOptions(const fb::Operator& op, TfliteOperator& out) {
  if (const auto* c = op.builtin_options_as_Conv2DOptions()) {
    out.padding = c->padding(), out.stride_w = c->stride_w(), out.stride_h = c->stride_h();
    out.activation = c->fused_activation_function();
    out.dilation_w = c->dilation_w_factor(), out.dilation_h = c->dilation_h_factor();
  } else if (const auto* d = op.builtin_options_as_DepthwiseConv2DOptions()) {
    out.padding = d->padding(), out.stride_w = d->stride_w(), out.stride_h = d->stride_h();
    out.depth_multiplier = d->depth_multiplier(), out.activation = d->fused_activation_function();
    out.dilation_w = d->dilation_w_factor(), out.dilation_h = d->dilation_h_factor();
  } else if (const auto* k = op.builtin_options_as_ConcatenationOptions()) {
    out.axis = k->axis(), out.activation = k->fused_activation_function();
  } else if (const auto* a = op.builtin_options_as_AddOptions()) {
    out.activation = a->fused_activation_function();
  } else if (const auto* r = op.builtin_options_as_ReshapeOptions()) {
    out.new_shape = Ints(r->new_shape());
  }
}

// The operator's builtin code: the newer int field, or the byte older files carry.
int BuiltinOf(const fb::OperatorCode& code) {
  if (code.custom_code() != nullptr) return -1;
  return std::max<int>(code.deprecated_builtin_code(), code.builtin_code());
}

Result<std::vector<TfliteTensor>> ReadTensors(const fb::Model& model, const fb::SubGraph& graph,
                                              const std::string& what) {
  std::vector<TfliteTensor> out;
  const auto* buffers = model.buffers();
  for (const auto* t : *graph.tensors()) {
    TfliteTensor tensor;
    tensor.name = t->name() ? t->name()->str() : "";
    tensor.shape = Ints(t->shape());
    tensor.type = t->type();
    if (t->buffer() != 0) {
      if (buffers == nullptr || t->buffer() >= buffers->size()) {
        return Broken(what, "tensor '" + tensor.name + "' names buffer " +
                                std::to_string(t->buffer()) + ", which does not exist");
      }
      if (const auto* data = buffers->Get(t->buffer())->data()) {
        tensor.data = std::span<const std::uint8_t>(data->data(), data->size());
      }
    }
    out.push_back(std::move(tensor));
  }
  return out;
}

Status CheckIndices(const std::vector<int>& indices, std::size_t tensors, const std::string& what,
                    const std::string& where) {
  for (int i : indices) {
    if (i < -1 || i >= static_cast<int>(tensors)) {
      return Broken(what, where + " names tensor " + std::to_string(i) + " of " +
                              std::to_string(tensors));
    }
  }
  return Status::Ok();
}

Result<std::vector<TfliteOperator>> ReadOperators(const fb::Model& model, const fb::SubGraph& graph,
                                                  std::size_t tensors, const std::string& what) {
  if (graph.operators() == nullptr) return Broken(what, "its graph has no operators");
  const auto* codes = model.operator_codes();
  std::vector<TfliteOperator> out;
  for (const auto* op : *graph.operators()) {
    if (codes == nullptr || op->opcode_index() >= codes->size()) {
      return Broken(what, "an operator names code " + std::to_string(op->opcode_index()) +
                              ", which does not exist");
    }
    TfliteOperator o;
    o.builtin = BuiltinOf(*codes->Get(op->opcode_index()));
    o.inputs = Ints(op->inputs());
    o.outputs = Ints(op->outputs());
    const std::string where = "operator " + std::to_string(out.size());
    SEEKD_RETURN_IF_ERROR(CheckIndices(o.inputs, tensors, what, where));
    SEEKD_RETURN_IF_ERROR(CheckIndices(o.outputs, tensors, what, where));
    ReadOptions(*op, o);
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace

std::string TfliteOpName(int builtin) {
  switch (static_cast<TfliteOp>(builtin)) {
    case TfliteOp::kAdd: return "ADD";
    case TfliteOp::kConcatenation: return "CONCATENATION";
    case TfliteOp::kConv2D: return "CONV_2D";
    case TfliteOp::kDepthwiseConv2D: return "DEPTHWISE_CONV_2D";
    case TfliteOp::kDequantize: return "DEQUANTIZE";
    case TfliteOp::kLogistic: return "LOGISTIC";
    case TfliteOp::kReshape: return "RESHAPE";
  }
  return builtin < 0 ? "custom" : "builtin " + std::to_string(builtin);
}

Result<TfliteGraph> ReadTfliteGraph(std::span<const std::uint8_t> bytes, const std::string& what) {
  // The identifier is read before the verifier runs: 8 bytes must be there to read.
  constexpr std::size_t kHeader = sizeof(flatbuffers::uoffset_t) + flatbuffers::kFileIdentifierLength;
  if (bytes.size() < kHeader) {
    return Broken(what, std::to_string(bytes.size()) + " bytes are too few for a flatbuffer");
  }
  flatbuffers::Verifier verifier(bytes.data(), bytes.size());
  if (!fb::ModelBufferHasIdentifier(bytes.data()) || !fb::VerifyModelBuffer(verifier)) {
    return Broken(what, "its flatbuffer does not verify (truncated or corrupt)");
  }
  const fb::Model& model = *fb::GetModel(bytes.data());
  if (model.subgraphs() == nullptr || model.subgraphs()->size() == 0 ||
      model.subgraphs()->Get(0)->tensors() == nullptr) {
    return Broken(what, "it has no graph");
  }
  const fb::SubGraph& graph = *model.subgraphs()->Get(0);
  SEEKD_ASSIGN_OR_RETURN(auto tensors, ReadTensors(model, graph, what));
  TfliteGraph out;
  out.tensors = std::move(tensors);
  out.inputs = Ints(graph.inputs());
  out.outputs = Ints(graph.outputs());
  SEEKD_RETURN_IF_ERROR(CheckIndices(out.inputs, out.tensors.size(), what, "the graph's inputs"));
  SEEKD_RETURN_IF_ERROR(CheckIndices(out.outputs, out.tensors.size(), what, "the graph's outputs"));
  SEEKD_ASSIGN_OR_RETURN(auto operators, ReadOperators(model, graph, out.tensors.size(), what));
  out.operators = std::move(operators);
  return out;
}

}  // namespace seekd::vision
