// TFLite models: ReadTfliteGraph verifies the flatbuffer before reading it and checks every
// index it follows. Whatever the bytes, it must return a graph whose indices all point at its
// tensors, or FAILED_PRECONDITION, never crash or read out of bounds.
#include <cstdint>
#include <cstdlib>
#include <span>

#include "seekd/vision/tflite_graph.hpp"

namespace {

bool InRange(const std::vector<int>& indices, std::size_t n) {
  for (int i : indices)
    if (i < -1 || i >= static_cast<int>(n)) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto graph = seekd::vision::ReadTfliteGraph(std::span<const std::uint8_t>(data, size), "input");
  if (!graph.ok()) {
    if (graph.status().code() != seekd::StatusCode::kFailedPrecondition) std::abort();
    return 0;
  }
  const std::size_t n = graph->tensors.size();
  if (!InRange(graph->inputs, n) || !InRange(graph->outputs, n)) std::abort();
  for (const auto& op : graph->operators)
    if (!InRange(op.inputs, n) || !InRange(op.outputs, n)) std::abort();
  for (const auto& t : graph->tensors)
    if (!t.data.empty() && (t.data.data() < data || t.data.data() + t.data.size() > data + size))
      std::abort();
  return 0;
}
