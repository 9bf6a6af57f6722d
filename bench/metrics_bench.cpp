// One scrape of seekd's metrics (docs/operations.md): Metrics::Text over a busy server's series,
// every method of the API answered with five status codes, a day's searches ended in each state
// on three cost functions, and ten robots.
#include <benchmark/benchmark.h>

#include "seekd/server/metrics.hpp"

namespace {

using seekd::server::Metrics;

void Fill(Metrics& m) {
  for (int method = 0; method < 40; ++method) {
    const std::string name =
        "/seekd.v1.Service" + std::to_string(method % 8) + "/Method" + std::to_string(method);
    for (const int code : {0, 3, 5, 7, 9}) m.RpcAnswered(name, code, 0.001 * (code + 1));
  }
  for (const char* cost : {"normal", "weighted", "expected_time"}) {
    for (const char* state : {"SUCCEEDED", "EXHAUSTED", "INCOMPLETE", "CANCELLED", "FAILED"}) {
      m.Count("seekd_searches_ended_total", {{"state", state}, {"cost_function", cost}}, 12);
      m.Observe("seekd_search_duration_seconds", {{"state", state}}, 420);
    }
  }
  Metrics::Samples robots;
  for (int r = 0; r < 10; ++r) robots.push_back({{{"robot", "robot-" + std::to_string(r)}}, 0});
  m.Read("seekd_robot_busy", [robots] { return robots; });
}

void BM_MetricsScrape(benchmark::State& state) {
  Metrics m;
  Fill(m);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = m.Text();
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_MetricsScrape)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
