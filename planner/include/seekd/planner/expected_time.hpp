#pragma once
// Plans that minimise the expected time until the targets are found.
//
// The model: location i holds target k with probability p_ki; searching it takes s_i seconds
// and finds what is there; travel between viewpoints takes t(a, b) seconds. For an order
// pi, C_i is the time at which the search of i ends, and the objective is
//   sum_k E[T_k] = sum_i P_i C_i,  P_i = sum_k p_ki,
// which equals, step by step, (travel + search) times the probability not yet searched. So
// the cost of adding j after the set S ending at `last` depends only on (S, last):
//   f(S + j, j) = min_last f(S, last) + (t(last, j) + s_j) (P_total - P(S)),
// a dynamic programme over subsets, O(2^n n^2) (exact for n up to 16 or so). Larger homes get a
// constructive heuristic (probability per unit time, Smith's rule with travel) improved by
// local search (or-opt moves of 1-3 locations, 2-opt reversals), anytime within a budget.
// A time-budget mode maximises the probability of finding the targets within T seconds.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "seekd/core/clock.hpp"
#include "seekd/core/status.hpp"
#include "seekd/planner/greedy.hpp"

namespace seekd::planner {

// One instance of the problem, in seconds. Index 0 of `travel_s` is the start, i + 1 location i.
struct TimeInstance {
  std::vector<double> probability;  // P_i, summed over the targets
  std::vector<double> search_s;     // s_i
  std::vector<double> travel_s;     // (n + 1) x (n + 1), row-major; +inf when unreachable
  size_t size() const { return probability.size(); }
  double travel(size_t from, size_t to) const {  // 0 = start, i + 1 = location i
    return travel_s[from * (size() + 1) + to];
  }
};

struct TimedOrder {
  std::vector<size_t> order;  // location indices
  double objective = 0;       // sum_i P_i C_i over the order, s
  bool optimal = false;       // proven optimal (exact programme)
};

// sum_i P_i C_i of an order (locations not in it contribute nothing); the C_i if `completion`.
double ExpectedTimeObjective(const TimeInstance& instance, const std::vector<size_t>& order,
                             std::vector<double>* completion = nullptr);

// The exact optimum over every order of every location with P_i > 0 (others are left out).
// INVALID_ARGUMENT above `max_n` locations with P_i > 0 (memory: 2^n n doubles).
[[nodiscard]] Result<TimedOrder> ExactExpectedTimeOrder(const TimeInstance& instance,
                                                        int max_n = 20);

struct HeuristicOptions {
  double budget_s = 0.05;        // wall time for local search, s
  const Clock* clock = nullptr;  // for the budget; steady time when null
  int max_passes = 1000;         // bound on improving passes, whatever the budget
};

// Ratio-rule construction then local search; every location with P_i > 0 that can be reached.
TimedOrder HeuristicExpectedTimeOrder(const TimeInstance& instance,
                                      const HeuristicOptions& options = {});

// The order maximising the probability searched within `budget_s` (exact up to `exact_max`
// locations, else greedy by probability per unit time with insertion), followed by the
// rest in expected-time order. `within` receives the probability searched by then.
TimedOrder TimeBudgetOrder(const TimeInstance& instance, double budget_s, int exact_max,
                           const HeuristicOptions& options, double* within);

enum class ExpectedTimeMode { kMinimiseExpectedTime, kTimeBudget };

struct ExpectedTimeOptions {
  double speed_mps = 0.3;
  ExpectedTimeMode mode = ExpectedTimeMode::kMinimiseExpectedTime;
  double time_budget_s = 0;  // for kTimeBudget
  int exact_max = 16;        // the exact programme up to this many locations
  HeuristicOptions heuristic;
};

struct ExpectedTimeInput {
  std::string id;
  std::string name;
  std::vector<double> target_probabilities;  // P(target k at this location), the targets' order
  std::vector<Eigen::Vector2d> viewpoints;   // candidates
  double search_s = 0;                       // how long searching it takes
};

struct ExpectedTimePlan {
  Plan plan;  // steps (prob = P_i, cost = C_i, the expected end of that search) and omissions
  std::vector<double> target_expected_s;  // E[T_k | found on a planned location], s
  std::vector<double> target_found;       // P(target k is on a planned location)
  double expected_s = 0;                  // sum_i P_i C_i
  double within_budget = 0;               // kTimeBudget: probability searched within T
  bool optimal = false;
};

// The instance behind a plan: each location with some probability and a viewpoint is
// represented by its candidate viewpoint nearest to `start` under `distance`; travel times come
// from `distance` between those points (path lengths with a path oracle) over the speed.
struct BuiltInstance {
  TimeInstance instance;               // location k of the instance is inputs[planned[k]]
  std::vector<size_t> planned;         // input indices
  std::vector<Eigen::Vector2d> where;  // the start, then each planned location's viewpoint
  std::vector<double> metres;          // (n + 1) x (n + 1) distances, +inf when unreachable
  std::vector<OmittedLocation> omitted;
};
BuiltInstance BuildTimeInstance(const std::vector<ExpectedTimeInput>& inputs,
                                const Eigen::Vector2d& start, double speed_mps,
                                DistanceOracle& distance);

// The order for an instance: exact up to options.exact_max locations, else the heuristic; or
// the time-budget mode, which sets `within_budget`.
TimedOrder SolveTimeInstance(const TimeInstance& instance, const ExpectedTimeOptions& options,
                             double* within_budget = nullptr);

// Solves the instance built from the inputs: exact up to options.exact_max locations, else the
// heuristic; or the time-budget mode.
ExpectedTimePlan PlanExpectedTime(const std::vector<ExpectedTimeInput>& inputs,
                                  const Eigen::Vector2d& start, const ExpectedTimeOptions& options,
                                  DistanceOracle& distance);

}  // namespace seekd::planner
