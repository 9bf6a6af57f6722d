#pragma once
// How good are the paper's greedy orders, by the measure that matters to the person waiting:
// the expected time until the targets are found? On seeded random homes (home_generator), each
// order is scored by the expected-time model (planner/expected_time.hpp) on the same instance:
// probabilities from the default table, step-by-step search durations, travel along paths on
// the costmap at 0.3 m/s. The exact optimum is the subset programme.

#include <cstdint>
#include <string>
#include <vector>

#include "seekd/core/prior.hpp"
#include "seekd/core/status.hpp"
#include "seekd/experiments/home_generator.hpp"
#include "seekd/maps/costmap.hpp"
#include "seekd/planner/expected_time.hpp"

namespace seekd::experiments {

struct PlannerStudyOptions {
  int homes = 200;
  std::uint64_t seed = 1;
  int min_locations = 5;  // homes outside [min, max] locations are skipped (and counted)
  int max_locations = 14;
  double speed_mps = 0.3;
  double heuristic_budget_s = 0.05;
};

struct PlannerStudyRow {
  std::string home;
  int locations = 0;  // planned (some probability, reachable)
  int targets = 0;
  // Expected time to find, summed over targets, s; the greedy orders with path-length d.
  double normal_euclidean = 0;  // the paper's rule exactly: straight-line d
  double normal = 0, weighted = 0, quadratic = 0, heuristic = 0, optimum = 0;
  double exact_ms = 0, heuristic_ms = 0;  // planning time, wall
};

struct PlannerStudy {
  std::vector<PlannerStudyRow> rows;
  int skipped_homes = 0;  // generated but outside the location range
};

[[nodiscard]] Result<PlannerStudy> RunPlannerStudy(const PlannerStudyOptions& options);

// A generated home's expected-time inputs: each location's viewpoints (seeded) reachable from
// the start, its step-by-step search time and, per target, P(at location) from the default
// table; `categories` gets the priors, location by location.
std::vector<planner::ExpectedTimeInput> StudyInputs(
    const GeneratedHome& home, const maps::Costmap& costmap, std::uint64_t seed, double speed_mps,
    std::vector<std::vector<PriorCategory>>& categories);

std::string PlannerStudyCsv(const PlannerStudy& study);
// Ratios to the optimum per planner (mean, p90, max, share within 0.1 %), and the lead of the
// expected-time planner over `normal`.
std::string PlannerStudyReport(const PlannerStudy& study, const PlannerStudyOptions& options);

}  // namespace seekd::experiments
