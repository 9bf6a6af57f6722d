// The team planner (several robots, one search) at 10 locations and 3 robots, the size up to
// which the exact split is the reference: the exact programme's latency, the heuristic's
// latency with its default 50 ms budget, and the heuristic's gap to the optimum over 100
// random homes (tests/planner/random_team.hpp: a 10 x 8 m home, each robot with its own start,
// speed 0.25-0.55 m/s and pace). Also the heuristic at 40 locations and 3 robots.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include "random_team.hpp"
#include "seekd/planner/team.hpp"

namespace {

using seekd::planner::TeamInstance;

TeamInstance Instance(size_t n, size_t robots, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return seekd::planner::RandomTeam(n, robots, rng);
}

void BM_ExactTeam(benchmark::State& state) {
  const TeamInstance in = Instance(static_cast<size_t>(state.range(0)), 3, 1);
  for (auto _ : state) {
    auto plan = seekd::planner::ExactTeamPlan(in);
    benchmark::DoNotOptimize(plan);
  }
}
BENCHMARK(BM_ExactTeam)->Arg(8)->Arg(10)->Unit(benchmark::kMillisecond);

void BM_HeuristicTeam(benchmark::State& state) {
  const TeamInstance in = Instance(static_cast<size_t>(state.range(0)), 3, 1);
  for (auto _ : state) {
    auto plan = seekd::planner::HeuristicTeamPlan(in);
    benchmark::DoNotOptimize(plan);
  }
}
BENCHMARK(BM_HeuristicTeam)->Arg(10)->Arg(40)->Unit(benchmark::kMillisecond);

// The gap over 100 homes of 10 locations and 3 robots: mean and worst, in percent.
void BM_HeuristicTeamGap(benchmark::State& state) {
  double mean = 0, worst = 0;
  for (auto _ : state) {
    mean = worst = 0;
    for (std::uint64_t seed = 1; seed <= 100; ++seed) {
      const TeamInstance in = Instance(10, 3, seed);
      const double exact = seekd::planner::ExactTeamPlan(in)->objective;
      const double gap = seekd::planner::HeuristicTeamPlan(in).objective / exact - 1;
      mean += gap / 100;
      worst = std::max(worst, gap);
    }
  }
  state.counters["mean_gap_pct"] = 100 * mean;
  state.counters["worst_gap_pct"] = 100 * worst;
}
BENCHMARK(BM_HeuristicTeamGap)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
