#include "seekd/planner/greedy.hpp"

#include <limits>

namespace seekd::planner {

std::string_view ToString(OmitReason r) {
  switch (r) {
    case OmitReason::kAllImpossible: return "every target is impossible there";
    case OmitReason::kNoViewpoint: return "no free viewpoint within the distance band";
    case OmitReason::kUnreachable: return "no viewpoint reachable from the robot";
  }
  return "unknown";
}

std::vector<std::optional<double>> EuclideanOracle::From(const Eigen::Vector2d& from,
                                                         const std::vector<Eigen::Vector2d>& to) {
  std::vector<std::optional<double>> out;
  out.reserve(to.size());
  for (const auto& p : to) out.emplace_back((p - from).norm());
  return out;
}

Plan PlanGreedy(const std::vector<PlanInput>& inputs, const Eigen::Vector2d& start,
                const GreedyOptions& options, DistanceOracle& distance, DistanceOracle& nearest) {
  Plan plan;
  std::vector<size_t> remaining;
  std::vector<double> prob(inputs.size());
  for (size_t i = 0; i < inputs.size(); ++i) {
    prob[i] = LocationValue(options.cost, inputs[i].target_categories);
    if (prob[i] <= 0) {
      plan.omitted.push_back({i, OmitReason::kAllImpossible});
    } else if (inputs[i].viewpoints.empty()) {
      plan.omitted.push_back({i, OmitReason::kNoViewpoint});
    } else {
      remaining.push_back(i);
    }
  }
  const bool same_oracle = &distance == &nearest;
  Eigen::Vector2d current = start;
  while (!remaining.empty()) {
    // All candidates of the remaining locations, measured in one call per oracle.
    std::vector<Eigen::Vector2d> candidates;
    std::vector<size_t> owner;
    for (size_t r = 0; r < remaining.size(); ++r) {
      for (const auto& v : inputs[remaining[r]].viewpoints) {
        candidates.push_back(v);
        owner.push_back(r);
      }
    }
    const auto near = nearest.From(current, candidates);
    const auto dist = same_oracle ? near : distance.From(current, candidates);

    // pos_i: per location, the candidate nearest under `nearest` whose `distance` is defined.
    std::vector<std::optional<size_t>> pos(remaining.size());
    for (size_t k = 0; k < candidates.size(); ++k) {
      if (!near[k] || !dist[k]) continue;
      auto& best = pos[owner[k]];
      if (!best || *near[k] < *near[*best]) best = k;
    }
    std::optional<size_t> chosen;  // index into remaining
    double chosen_cost = -std::numeric_limits<double>::infinity();
    for (size_t r = 0; r < remaining.size(); ++r) {
      if (!pos[r]) continue;
      const double c = Cost(options.cost, prob[remaining[r]], *dist[*pos[r]], options.weight);
      if (!chosen || c > chosen_cost) {
        chosen = r;
        chosen_cost = c;
      }
    }
    if (!chosen) {
      for (size_t i : remaining) plan.omitted.push_back({i, OmitReason::kUnreachable});
      break;
    }
    const size_t k = *pos[*chosen];
    PlanStep step;
    step.location = remaining[*chosen];
    step.viewpoint = candidates[k];
    step.distance_m = *dist[k];
    step.travel_time_s = step.distance_m / options.speed_mps;
    step.prob = prob[step.location];
    step.cost = chosen_cost;
    step.route = distance.Route(current, step.viewpoint);
    plan.total_distance_m += step.distance_m;
    plan.total_time_s += step.travel_time_s;
    current = step.viewpoint;
    plan.steps.push_back(std::move(step));
    remaining.erase(remaining.begin() + static_cast<long>(*chosen));
  }
  return plan;
}

}  // namespace seekd::planner
