// Planning latency of the expected-time planner by number of locations: the exact subset
// programme (n = 5, 10, 16) and the heuristic (n = 50, 100, 200; construction plus local search
// run to convergence, and with the default 50 ms budget). Instances: locations at random points
// of a 20 m square, travel at 0.3 m/s in straight lines, search 30-90 s, random probabilities.
#include <benchmark/benchmark.h>

#include <random>

#include "seekd/planner/expected_time.hpp"

namespace {

using seekd::planner::TimeInstance;

TimeInstance Instance(size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector2d> at = {{10, 10}};
  TimeInstance in;
  for (size_t i = 0; i < n; ++i) {
    at.emplace_back(20 * u(rng), 20 * u(rng));
    in.probability.push_back(u(rng));
    in.search_s.push_back(30 + 60 * u(rng));
  }
  in.travel_s.resize((n + 1) * (n + 1));
  for (size_t a = 0; a <= n; ++a)
    for (size_t b = 0; b <= n; ++b) in.travel_s[a * (n + 1) + b] = (at[a] - at[b]).norm() / 0.3;
  return in;
}

void BM_Exact(benchmark::State& state) {
  const TimeInstance in = Instance(static_cast<size_t>(state.range(0)), 1);
  for (auto _ : state) {
    auto order = seekd::planner::ExactExpectedTimeOrder(in, 16);
    benchmark::DoNotOptimize(order);
  }
}
BENCHMARK(BM_Exact)->Arg(5)->Arg(10)->Arg(16)->Unit(benchmark::kMillisecond);

void BM_HeuristicToConvergence(benchmark::State& state) {
  const TimeInstance in = Instance(static_cast<size_t>(state.range(0)), 1);
  seekd::planner::HeuristicOptions options;
  options.budget_s = 60;  // let local search finish
  double objective = 0;
  for (auto _ : state) {
    auto order = seekd::planner::HeuristicExpectedTimeOrder(in, options);
    objective = order.objective;
    benchmark::DoNotOptimize(order);
  }
  state.counters["objective_s"] = objective;
}
BENCHMARK(BM_HeuristicToConvergence)
    ->Arg(10)
    ->Arg(16)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMillisecond);

void BM_HeuristicDefaultBudget(benchmark::State& state) {
  const TimeInstance in = Instance(static_cast<size_t>(state.range(0)), 1);
  double objective = 0;
  for (auto _ : state) {
    auto order = seekd::planner::HeuristicExpectedTimeOrder(in, {});
    objective = order.objective;
    benchmark::DoNotOptimize(order);
  }
  state.counters["objective_s"] = objective;
}
BENCHMARK(BM_HeuristicDefaultBudget)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
