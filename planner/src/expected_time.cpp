#include "seekd/planner/expected_time.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>

namespace seekd::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Locations worth planning: some probability and reachable from the start.
std::vector<size_t> Candidates(const TimeInstance& in) {
  std::vector<size_t> out;
  for (size_t i = 0; i < in.size(); ++i) {
    if (in.probability[i] > 0 && std::isfinite(in.travel(0, i + 1))) out.push_back(i);
  }
  return out;
}

double Now(const HeuristicOptions& o) { return o.clock ? o.clock->NowS() : SteadyClock().NowS(); }

// P(S) for every subset S of the candidates `loc` (bit a = loc[a]).
std::vector<double> SubsetMass(const TimeInstance& in, const std::vector<size_t>& loc) {
  const size_t full = (size_t{1} << loc.size()) - 1;
  std::vector<double> mass(full + 1, 0.0);
  for (size_t s = 1; s <= full; ++s) {
    mass[s] = mass[s & (s - 1)] + in.probability[loc[std::countr_zero(s)]];
  }
  return mass;
}

// The order a subset programme chose, from its parent table ((set, last) -> previous last).
std::vector<size_t> Reconstruct(const std::vector<std::uint8_t>& parent,
                                const std::vector<size_t>& loc, size_t set, size_t last) {
  const size_t m = loc.size();
  std::vector<size_t> order;
  while (set) {
    order.push_back(loc[last]);
    const std::uint8_t p = parent[set * m + last];
    set &= ~(size_t{1} << last);
    last = p;
  }
  std::reverse(order.begin(), order.end());
  return order;
}

// Probability per unit time from the current position (start = 0, location i = i + 1).
std::vector<size_t> RatioRule(const TimeInstance& in, std::vector<size_t> left, size_t from) {
  std::vector<size_t> order;
  while (!left.empty()) {
    size_t best = 0;
    double best_ratio = -1;
    for (size_t k = 0; k < left.size(); ++k) {
      const size_t j = left[k];
      const double dt = in.travel(from, j + 1) + in.search_s[j];
      if (!std::isfinite(dt)) continue;
      const double ratio = dt > 0 ? in.probability[j] / dt : kInf;
      if (ratio > best_ratio) {
        best_ratio = ratio;
        best = k;
      }
    }
    if (best_ratio < 0) break;  // the rest cannot be reached from here
    order.push_back(left[best]);
    from = left[best] + 1;
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return order;
}

// Improving or-opt moves (a run of 1-3 locations elsewhere) and 2-opt reversals until none is
// left or the budget is spent.
void LocalSearch(const TimeInstance& in, std::vector<size_t>& order, double& objective,
                 const HeuristicOptions& options) {
  const double t0 = Now(options);
  const size_t n = order.size();
  if (n < 2) return;
  std::vector<size_t> trial(n);
  auto out_of_time = [&] { return Now(options) - t0 > options.budget_s; };
  for (int pass = 0; pass < options.max_passes; ++pass) {
    bool improved = false;
    for (size_t len = 1; len <= 3 && len < n; ++len) {
      std::vector<size_t> rest;
      for (size_t i = 0; i + len <= n; ++i) {
        // Remove order[i, i + len), insert it so that it starts at k in the result.
        rest.clear();
        for (size_t a = 0; a < n; ++a)
          if (a < i || a >= i + len) rest.push_back(order[a]);
        for (size_t k = 0; k + len <= n; ++k) {
          if (k == i) continue;
          size_t w = 0;
          for (size_t a = 0; a < k; ++a) trial[w++] = rest[a];
          for (size_t a = 0; a < len; ++a) trial[w++] = order[i + a];
          for (size_t a = k; a < rest.size(); ++a) trial[w++] = rest[a];
          const double value = ExpectedTimeObjective(in, trial);
          if (value < objective - 1e-9) {
            order = trial;
            objective = value;
            improved = true;
            break;  // `rest` came from the old order
          }
        }
        if (out_of_time()) return;
      }
    }
    for (size_t i = 0; i + 1 < n; ++i) {
      for (size_t j = i + 1; j < n; ++j) {
        trial = order;
        std::reverse(trial.begin() + static_cast<std::ptrdiff_t>(i),
                     trial.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        const double value = ExpectedTimeObjective(in, trial);
        if (value < objective - 1e-9) {
          order = trial;
          objective = value;
          improved = true;
        }
      }
      if (out_of_time()) return;
    }
    if (!improved) return;
  }
}

}  // namespace

double ExpectedTimeObjective(const TimeInstance& in, const std::vector<size_t>& order,
                             std::vector<double>* completion) {
  double t = 0, objective = 0;
  size_t from = 0;
  if (completion) completion->clear();
  for (size_t i : order) {
    t += in.travel(from, i + 1) + in.search_s[i];
    objective += in.probability[i] * t;
    if (completion) completion->push_back(t);
    from = i + 1;
  }
  return objective;
}

Result<TimedOrder> ExactExpectedTimeOrder(const TimeInstance& in, int max_n) {
  const std::vector<size_t> loc = Candidates(in);
  const size_t m = loc.size();
  if (static_cast<int>(m) > max_n) {
    return Status::InvalidArgument("the exact planner takes at most " + std::to_string(max_n) +
                                   " locations; this plan has " + std::to_string(m));
  }
  TimedOrder result;
  result.optimal = true;
  if (m == 0) return result;
  const size_t full = (size_t{1} << m) - 1;
  const std::vector<double> mass = SubsetMass(in, loc);
  const double total = mass[full];
  std::vector<double> f((full + 1) * m, kInf);
  std::vector<std::uint8_t> parent((full + 1) * m, 0xff);
  // Travel between candidates, and from the start, in local indices.
  std::vector<double> t(m * m), t0(m), s(m);
  for (size_t a = 0; a < m; ++a) {
    t0[a] = in.travel(0, loc[a] + 1);
    s[a] = in.search_s[loc[a]];
    for (size_t b = 0; b < m; ++b) t[a * m + b] = in.travel(loc[a] + 1, loc[b] + 1);
  }
  for (size_t j = 0; j < m; ++j) f[(size_t{1} << j) * m + j] = (t0[j] + s[j]) * total;
  for (size_t set = 1; set <= full; ++set) {
    const double remaining = total - mass[set];
    const double* fs = &f[set * m];
    for (size_t last = 0; last < m; ++last) {
      const double base = fs[last];
      if (!std::isfinite(base)) continue;
      const double* row = &t[last * m];
      for (size_t j = 0; j < m; ++j) {
        if (set & (size_t{1} << j)) continue;
        const double value = base + (row[j] + s[j]) * remaining;
        const size_t next = (set | (size_t{1} << j)) * m + j;
        if (value < f[next]) {
          f[next] = value;
          parent[next] = static_cast<std::uint8_t>(last);
        }
      }
    }
  }
  size_t last = 0;
  double best = kInf;
  for (size_t j = 0; j < m; ++j) {
    if (f[full * m + j] < best) {
      best = f[full * m + j];
      last = j;
    }
  }
  if (!std::isfinite(best)) {
    // Some candidates cannot reach each other: plan what the heuristic can.
    TimedOrder h = HeuristicExpectedTimeOrder(in, {});
    h.optimal = false;
    return h;
  }
  result.order = Reconstruct(parent, loc, full, last);
  result.objective = ExpectedTimeObjective(in, result.order);
  return result;
}

TimedOrder HeuristicExpectedTimeOrder(const TimeInstance& in, const HeuristicOptions& options) {
  TimedOrder result;
  result.order = RatioRule(in, Candidates(in), 0);
  result.objective = ExpectedTimeObjective(in, result.order);
  LocalSearch(in, result.order, result.objective, options);
  return result;
}

namespace {

// The most probability within the budget, exactly: a dynamic programme over the subsets.
std::vector<size_t> ExactBudgetSet(const TimeInstance& in, const std::vector<size_t>& loc,
                                   double budget_s) {
  const size_t m = loc.size();
  // g(S, last): the least time to have searched S, ending at last.
  const size_t full = (size_t{1} << m) - 1;
  std::vector<double> g((full + 1) * m, kInf);
  std::vector<std::uint8_t> parent((full + 1) * m, 0xff);
  for (size_t j = 0; j < m; ++j)
    g[(size_t{1} << j) * m + j] = in.travel(0, loc[j] + 1) + in.search_s[loc[j]];
  const std::vector<double> masses = SubsetMass(in, loc);
  size_t best_set = 0, best_last = 0;
  double best_mass = 0, best_time = kInf;
  for (size_t set = 1; set <= full; ++set) {
    const double mass = masses[set];
    for (size_t last = 0; last < m; ++last) {
      const double base = g[set * m + last];
      if (!(base <= budget_s)) continue;
      if (mass > best_mass + 1e-12 || (mass > best_mass - 1e-12 && base < best_time)) {
        best_mass = mass;
        best_time = base;
        best_set = set;
        best_last = last;
      }
      for (size_t j = 0; j < m; ++j) {
        if (set & (size_t{1} << j)) continue;
        const double value = base + in.travel(loc[last] + 1, loc[j] + 1) + in.search_s[loc[j]];
        const size_t next = (set | (size_t{1} << j)) * m + j;
        if (value < g[next]) {
          g[next] = value;
          parent[next] = static_cast<std::uint8_t>(last);
        }
      }
    }
  }
  return Reconstruct(parent, loc, best_set, best_last);
}

// The expected-time order's prefix within the budget, then cheapest insertions of the rest
// while the budget allows, most probable first.
std::vector<size_t> HeuristicBudgetSet(const TimeInstance& in, double budget_s,
                                       const HeuristicOptions& options) {
  std::vector<size_t> chosen;
  const TimedOrder base = HeuristicExpectedTimeOrder(in, options);
  std::vector<double> completion;
  ExpectedTimeObjective(in, base.order, &completion);
  size_t k = 0;
  while (k < base.order.size() && completion[k] <= budget_s) ++k;
  chosen.assign(base.order.begin(), base.order.begin() + static_cast<std::ptrdiff_t>(k));
  std::vector<size_t> rest(base.order.begin() + static_cast<std::ptrdiff_t>(k), base.order.end());
  std::stable_sort(rest.begin(), rest.end(),
                   [&](size_t a, size_t b) { return in.probability[a] > in.probability[b]; });
  for (size_t j : rest) {
    std::vector<size_t> best;
    double best_end = kInf;
    for (size_t pos = 0; pos <= chosen.size(); ++pos) {
      std::vector<size_t> trial = chosen;
      trial.insert(trial.begin() + static_cast<std::ptrdiff_t>(pos), j);
      ExpectedTimeObjective(in, trial, &completion);
      if (completion.back() <= budget_s && completion.back() < best_end) {
        best_end = completion.back();
        best = std::move(trial);
      }
    }
    if (!best.empty()) chosen = std::move(best);
  }
  return chosen;
}

}  // namespace

TimedOrder TimeBudgetOrder(const TimeInstance& in, double budget_s, int exact_max,
                           const HeuristicOptions& options, double* within) {
  const std::vector<size_t> loc = Candidates(in);
  const size_t m = loc.size();
  std::vector<size_t> chosen;
  if (m > 0 && static_cast<int>(m) <= exact_max) {
    chosen = ExactBudgetSet(in, loc, budget_s);
  } else if (m > 0) {
    chosen = HeuristicBudgetSet(in, budget_s, options);
  }
  double mass = 0;
  for (size_t i : chosen) mass += in.probability[i];
  if (within) *within = mass;
  // The rest, in probability-per-time order from where the budgeted part ends.
  std::vector<size_t> left;
  for (size_t i : loc)
    if (std::find(chosen.begin(), chosen.end(), i) == chosen.end()) left.push_back(i);
  TimedOrder result;
  result.order = chosen;
  const auto tail = RatioRule(in, left, chosen.empty() ? 0 : chosen.back() + 1);
  result.order.insert(result.order.end(), tail.begin(), tail.end());
  result.objective = ExpectedTimeObjective(in, result.order);
  result.optimal = static_cast<int>(m) <= exact_max;
  return result;
}

BuiltInstance BuildTimeInstance(const std::vector<ExpectedTimeInput>& inputs,
                                const Eigen::Vector2d& start, double speed_mps,
                                DistanceOracle& distance) {
  BuiltInstance out;
  // Locations with some probability and a viewpoint; the rest are left out with the reason.
  std::vector<size_t> kept;
  std::vector<Eigen::Vector2d> points;
  std::vector<size_t> group_of;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const auto& in = inputs[i];
    const double p =
        std::accumulate(in.target_probabilities.begin(), in.target_probabilities.end(), 0.0);
    if (p <= 0) {
      out.omitted.push_back({i, OmitReason::kAllImpossible});
      continue;
    }
    if (in.viewpoints.empty()) {
      out.omitted.push_back({i, OmitReason::kNoViewpoint});
      continue;
    }
    for (const auto& v : in.viewpoints) {
      points.push_back(v);
      group_of.push_back(kept.size());
    }
    kept.push_back(i);
  }
  const auto nearest = distance.NearestPerGroup(start, points, group_of, kept.size(), nullptr);
  out.where = {start};
  for (size_t g = 0; g < kept.size(); ++g) {
    if (!nearest[g].point) {
      out.omitted.push_back({kept[g], OmitReason::kUnreachable});
      continue;
    }
    out.planned.push_back(kept[g]);
    out.where.push_back(points[*nearest[g].point]);
  }
  const size_t n = out.planned.size();
  TimeInstance& instance = out.instance;
  instance.travel_s.assign((n + 1) * (n + 1), kInf);
  out.metres.assign((n + 1) * (n + 1), kInf);
  for (size_t a = 0; a <= n; ++a) {
    const auto d = distance.From(out.where[a], out.where);
    for (size_t b = 0; b <= n; ++b) {
      if (d[b]) {
        out.metres[a * (n + 1) + b] = *d[b];
        instance.travel_s[a * (n + 1) + b] = *d[b] / speed_mps;
      }
    }
  }
  for (size_t i : out.planned) {
    const auto& tp = inputs[i].target_probabilities;
    instance.probability.push_back(std::accumulate(tp.begin(), tp.end(), 0.0));
    instance.search_s.push_back(inputs[i].search_s);
  }
  return out;
}

TimedOrder SolveTimeInstance(const TimeInstance& instance, const ExpectedTimeOptions& options,
                             double* within_budget) {
  if (options.mode == ExpectedTimeMode::kTimeBudget) {
    double within = 0;
    TimedOrder order = TimeBudgetOrder(instance, options.time_budget_s, options.exact_max,
                                       options.heuristic, &within);
    if (within_budget) *within_budget = within;
    return order;
  }
  if (static_cast<int>(Candidates(instance).size()) <= options.exact_max) {
    return *ExactExpectedTimeOrder(instance, options.exact_max);
  }
  return HeuristicExpectedTimeOrder(instance, options.heuristic);
}

ExpectedTimePlan PlanExpectedTime(const std::vector<ExpectedTimeInput>& inputs,
                                  const Eigen::Vector2d& start, const ExpectedTimeOptions& options,
                                  DistanceOracle& distance) {
  ExpectedTimePlan out;
  const size_t targets = inputs.empty() ? 0 : inputs.front().target_probabilities.size();
  BuiltInstance built = BuildTimeInstance(inputs, start, options.speed_mps, distance);
  out.plan.omitted = built.omitted;
  const TimeInstance& instance = built.instance;
  const std::vector<size_t>& planned = built.planned;
  const std::vector<Eigen::Vector2d>& where = built.where;
  const std::vector<double>& metres = built.metres;
  const size_t n = planned.size();

  const TimedOrder order = SolveTimeInstance(instance, options, &out.within_budget);
  out.optimal = order.optimal;
  out.expected_s = order.objective;
  std::vector<double> completion;
  ExpectedTimeObjective(instance, order.order, &completion);
  out.target_expected_s.assign(targets, 0);
  out.target_found.assign(targets, 0);
  size_t from = 0;
  for (size_t k = 0; k < order.order.size(); ++k) {
    const size_t local = order.order[k];
    const size_t input = planned[local];
    PlanStep step;
    step.location = input;
    step.viewpoint = where[local + 1];
    step.distance_m = metres[from * (n + 1) + local + 1];
    step.travel_time_s = instance.travel(from, local + 1);
    step.prob = instance.probability[local];
    step.cost = completion[k];
    step.route = distance.Route(where[from], step.viewpoint);
    out.plan.total_distance_m += step.distance_m;
    out.plan.total_time_s += step.travel_time_s;
    for (size_t t = 0; t < targets; ++t) {
      const double p = inputs[input].target_probabilities[t];
      out.target_expected_s[t] += p * completion[k];
      out.target_found[t] += p;
    }
    out.plan.steps.push_back(std::move(step));
    from = local + 1;
  }
  for (size_t t = 0; t < targets; ++t) {
    if (out.target_found[t] > 0) out.target_expected_s[t] /= out.target_found[t];
  }
  // Planned but left out of the order (cut off from the others): unreachable.
  for (size_t local = 0; local < n; ++local) {
    if (std::find(order.order.begin(), order.order.end(), local) == order.order.end())
      out.plan.omitted.push_back({planned[local], OmitReason::kUnreachable});
  }
  return out;
}

}  // namespace seekd::planner
