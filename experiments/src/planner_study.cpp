#include "seekd/experiments/planner_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "seekd/experiments/format.hpp"
#include "seekd/experiments/home_generator.hpp"
#include "seekd/experiments/statistics.hpp"
#include "seekd/maps/costmap.hpp"
#include "seekd/maps/viewpoints.hpp"
#include "seekd/planner/belief.hpp"
#include "seekd/planner/cost.hpp"
#include "seekd/planner/expected_time.hpp"
#include "seekd/planner/path_oracle.hpp"
#include "seekd/planner/strategy.hpp"

namespace seekd::experiments {
namespace {

// The paper's greedy rule on the instance: from where the robot is, the location with the
// highest value - d (d the path length in metres between the representative viewpoints).
// With `euclidean`, d is the straight line as in the paper (eq. 2.2).
std::vector<size_t> GreedyOrder(const planner::BuiltInstance& built,
                                const std::vector<std::vector<PriorCategory>>& categories,
                                planner::CostFunction f, bool euclidean = false) {
  const size_t n = built.planned.size();
  std::vector<bool> done(n, false);
  std::vector<size_t> order;
  size_t from = 0;
  for (size_t step = 0; step < n; ++step) {
    double best = -INFINITY;
    size_t pick = n;
    for (size_t k = 0; k < n; ++k) {
      if (done[k]) continue;
      double d = built.metres[from * (n + 1) + k + 1];
      if (!std::isfinite(d)) continue;
      if (euclidean) d = (built.where[from] - built.where[k + 1]).norm();
      const double value = planner::LocationValue(f, categories[built.planned[k]]);
      if (value <= 0) continue;
      const double cost = planner::Cost(f, value, d);
      if (cost > best) {
        best = cost;
        pick = k;
      }
    }
    if (pick == n) break;
    done[pick] = true;
    order.push_back(pick);
    from = pick + 1;
  }
  return order;
}

double Ms(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

// The home of attempt k: 2 x 2 or 3 x 2 rooms.
Result<GeneratedHome> StudyHome(const PlannerStudyOptions& options, std::uint64_t k,
                                std::uint64_t& seed) {
  HomeOptions ho;
  ho.seed = seed = options.seed * 1000003 + k;
  ho.rooms_x = 2 + static_cast<int>(k % 2);
  ho.rooms_y = 2;
  char name[32];
  std::snprintf(name, sizeof name, "home-%04d", static_cast<int>(k));
  return GenerateHome(ho, name);
}

}  // namespace

std::vector<planner::ExpectedTimeInput> StudyInputs(
    const GeneratedHome& home, const maps::Costmap& costmap, std::uint64_t seed, double speed_mps,
    std::vector<std::vector<PriorCategory>>& categories) {
  const auto start_cell = costmap.CellAt(home.start.head<2>());
  const auto component = costmap.Components()[costmap.Index(*start_cell)];
  std::mt19937_64 rng(seed);
  const planner::StrategyOptions strategy;
  std::vector<planner::ExpectedTimeInput> inputs;
  for (const auto& l : home.locations) {
    planner::ExpectedTimeInput in;
    in.id = in.name = l.name;
    std::vector<PriorCategory> cats;
    for (const auto& t : home.targets) cats.push_back(l.priors.at(t));
    categories.push_back(cats);
    in.viewpoints = maps::GenerateViewpoints(l.polygon, costmap, component, {}, rng);
    in.search_s = planner::EstimateSearchSeconds(planner::Strategy::kStepByStep, strategy,
                                                 l.polygon, speed_mps);
    inputs.push_back(std::move(in));
  }
  const planner::ProbabilityTable table;
  for (size_t t = 0; t < home.targets.size(); ++t) {
    std::vector<PriorCategory> column;
    for (const auto& c : categories) column.push_back(c[t]);
    const auto p = planner::LocationProbabilities(column, table);
    for (size_t i = 0; i < inputs.size(); ++i) inputs[i].target_probabilities.push_back(p[i]);
  }
  return inputs;
}

namespace {

// The home's expected-time instance from where the robot starts.
planner::BuiltInstance InstanceOf(const GeneratedHome& home, std::uint64_t seed, double speed_mps,
                                  std::vector<std::vector<PriorCategory>>& categories) {
  const maps::Costmap costmap(home.grid);
  const auto inputs = StudyInputs(home, costmap, seed, speed_mps, categories);
  planner::PathOracle oracle(costmap);
  return planner::BuildTimeInstance(inputs, home.start.head<2>(), speed_mps, oracle);
}

// Every planner's expected time on the instance, the exact optimum and the times they took.
Result<PlannerStudyRow> Compare(const planner::BuiltInstance& built,
                                const std::vector<std::vector<PriorCategory>>& categories,
                                const PlannerStudyOptions& options) {
  PlannerStudyRow row;
  const auto& inst = built.instance;
  row.normal_euclidean = planner::ExpectedTimeObjective(
      inst, GreedyOrder(built, categories, planner::CostFunction::kNormal, true));
  row.normal = planner::ExpectedTimeObjective(
      inst, GreedyOrder(built, categories, planner::CostFunction::kNormal));
  row.weighted = planner::ExpectedTimeObjective(
      inst, GreedyOrder(built, categories, planner::CostFunction::kWeighted));
  row.quadratic = planner::ExpectedTimeObjective(
      inst, GreedyOrder(built, categories, planner::CostFunction::kQuadratic));
  auto t0 = std::chrono::steady_clock::now();
  planner::HeuristicOptions ho_options;
  ho_options.budget_s = options.heuristic_budget_s;
  row.heuristic = planner::HeuristicExpectedTimeOrder(inst, ho_options).objective;
  auto t1 = std::chrono::steady_clock::now();
  auto exact = planner::ExactExpectedTimeOrder(inst, 16);
  auto t2 = std::chrono::steady_clock::now();
  if (!exact.ok()) return exact.status();
  row.optimum = exact->objective;
  row.heuristic_ms = Ms(t1 - t0);
  row.exact_ms = Ms(t2 - t1);
  return row;
}

}  // namespace

Result<PlannerStudy> RunPlannerStudy(const PlannerStudyOptions& options) {
  if (options.homes < 1) return Status::InvalidArgument("homes must be at least 1");
  if (options.min_locations < 1 || options.max_locations < options.min_locations ||
      options.max_locations > 16) {
    return Status::InvalidArgument("locations: 1 <= min <= max <= 16 (the exact planner's range)");
  }
  PlannerStudy study;
  for (std::uint64_t k = 0; static_cast<int>(study.rows.size()) < options.homes; ++k) {
    if (k > static_cast<std::uint64_t>(options.homes) * 50)
      return Status::Internal("could not generate enough homes in the location range");
    std::uint64_t seed = 0;
    SEEKD_ASSIGN_OR_RETURN(auto home, StudyHome(options, k, seed));
    std::vector<std::vector<PriorCategory>> categories;
    const planner::BuiltInstance built = InstanceOf(home, seed, options.speed_mps, categories);
    const int n = static_cast<int>(built.planned.size());
    if (n < options.min_locations || n > options.max_locations) {
      ++study.skipped_homes;
      continue;
    }
    SEEKD_ASSIGN_OR_RETURN(auto row, Compare(built, categories, options));
    row.home = home.name;
    row.locations = n;
    row.targets = static_cast<int>(home.targets.size());
    study.rows.push_back(std::move(row));
  }
  return study;
}

std::string PlannerStudyCsv(const PlannerStudy& study) {
  std::string out =
      "home,locations,targets,normal_euclidean_s,normal_s,weighted_s,quadratic_s,heuristic_s,"
      "optimum_s,heuristic_ms,"
      "exact_ms\n";
  for (const auto& r : study.rows) {
    out += r.home + "," + std::to_string(r.locations) + "," + std::to_string(r.targets) + "," +
           Fixed(r.normal_euclidean, 3) + "," + Fixed(r.normal, 3) + "," + Fixed(r.weighted, 3) +
           "," + Fixed(r.quadratic, 3) + "," + Fixed(r.heuristic, 3) + "," + Fixed(r.optimum, 3) +
           "," + Fixed(r.heuristic_ms, 3) + "," + Fixed(r.exact_ms, 3) + "\n";
  }
  return out;
}

std::string PlannerStudyReport(const PlannerStudy& study, const PlannerStudyOptions& options) {
  std::string out = "# Expected time to find: the paper's greedy orders against the optimum\n\n";
  out += std::to_string(study.rows.size()) + " generated homes (2 x 2 or 3 x 2 rooms) with " +
         std::to_string(options.min_locations) + "-" + std::to_string(options.max_locations) +
         " locations worth searching, seed " + std::to_string(options.seed) + " (" +
         std::to_string(study.skipped_homes) +
         " generated homes outside that range were skipped). Each order is scored by the "
         "expected-time model: P(target at location) from the default table (guaranteed 1.0, "
         "likely 0.6, unlikely 0.2, normalised per target), step-by-step search durations, "
         "travel along costmap paths at " +
         Fixed(options.speed_mps, 1) +
         " m/s; the greedy rule uses the same path distances. Ratio = expected time / optimum "
         "(the exact subset programme).\n\n";
  out +=
      "| planner | mean ratio | p90 | max | optimal (within 0.1 %) | mean expected time (s) "
      "|\n| --- | --- | --- | --- | --- | --- |\n";
  auto line = [&](const std::string& name, auto get) {
    std::vector<double> ratio, value;
    int optimal = 0;
    for (const auto& r : study.rows) {
      const double q = get(r) / r.optimum;
      ratio.push_back(q);
      value.push_back(get(r));
      optimal += q <= 1.001;
    }
    const Summary s = Summarise(ratio);
    out += "| " + name + " | " + Fixed(s.mean, 4) + " | " + Fixed(Quantile(ratio, 0.9), 4) + " | " +
           Fixed(s.max, 4) + " | " + Fixed(100.0 * optimal / std::max<size_t>(1, ratio.size()), 1) +
           " % | " + Fixed(Summarise(value).mean, 1) + " |\n";
  };
  line("normal (paper), straight-line d",
       [](const PlannerStudyRow& r) { return r.normal_euclidean; });
  line("normal (paper)", [](const PlannerStudyRow& r) { return r.normal; });
  line("weighted (paper)", [](const PlannerStudyRow& r) { return r.weighted; });
  line("quadratic (paper)", [](const PlannerStudyRow& r) { return r.quadratic; });
  line("expected_time, heuristic", [](const PlannerStudyRow& r) { return r.heuristic; });
  line("expected_time, exact", [](const PlannerStudyRow& r) { return r.optimum; });
  std::vector<double> lead, slower, exact_ms, heuristic_ms;
  for (const auto& r : study.rows) {
    lead.push_back(1 - r.optimum / r.normal);
    slower.push_back(r.normal / r.optimum - 1);
    exact_ms.push_back(r.exact_ms);
    heuristic_ms.push_back(r.heuristic_ms);
  }
  out += "\nAgainst `normal` (path distances): `normal` takes " +
         Fixed(100 * Summarise(slower).mean, 1) +
         " % longer than the expected-time planner on average; put the other way, the "
         "expected-time planner saves " +
         Fixed(100 * Summarise(lead).mean, 1) +
         " % of `normal`'s expected time on average (median " +
         Fixed(100 * Summarise(lead).median, 1) + " %, p90 " + Fixed(100 * Quantile(lead, 0.9), 1) +
         " %). Planning time per home: exact median " + Fixed(Summarise(exact_ms).median, 3) +
         " ms (max " + Fixed(Summarise(exact_ms).max, 3) + " ms), heuristic median " +
         Fixed(Summarise(heuristic_ms).median, 3) + " ms (max " +
         Fixed(Summarise(heuristic_ms).max, 3) + " ms).\n";
  return out;
}

}  // namespace seekd::experiments
