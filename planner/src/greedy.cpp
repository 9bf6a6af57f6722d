#include "seekd/planner/greedy.hpp"

#include <limits>

namespace seekd::planner {

std::string_view ToString(OmitReason r) {
  switch (r) {
    case OmitReason::kAllImpossible:
      return "every target is impossible there";
    case OmitReason::kNoViewpoint:
      return "no free viewpoint within the distance band";
    case OmitReason::kUnreachable:
      return "no viewpoint reachable from the robot";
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

std::vector<GroupNearest> DistanceOracle::NearestPerGroup(
    const Eigen::Vector2d& from, const std::vector<Eigen::Vector2d>& points,
    const std::vector<size_t>& group_of, size_t groups, const std::vector<double>*) {
  const auto d = From(from, points);
  std::vector<GroupNearest> out(groups);
  for (size_t k = 0; k < points.size(); ++k) {
    if (!d[k]) continue;
    auto& g = out[group_of[k]];
    if (!g.point || *d[k] < g.distance_m) {
      g.point = k;
      g.distance_m = *d[k];
    }
  }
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
  // The cost is bonus - distance, so an oracle may prune with bonus = the weighted prob.
  const double prob_factor = options.cost == CostFunction::kWeighted ? options.weight : 1.0;
  Eigen::Vector2d current = start;
  while (!remaining.empty()) {
    std::vector<Eigen::Vector2d> candidates;
    std::vector<size_t> owner;  // index into remaining
    std::vector<double> bonus;
    for (size_t r = 0; r < remaining.size(); ++r) {
      for (const auto& v : inputs[remaining[r]].viewpoints) {
        candidates.push_back(v);
        owner.push_back(r);
      }
      bonus.push_back(prob_factor * prob[remaining[r]]);
    }
    // pos_i and d(current, pos_i) for each remaining location.
    std::vector<GroupNearest> near;
    if (&distance == &nearest) {
      near = distance.NearestPerGroup(current, candidates, owner, remaining.size(), &bonus);
    } else {
      // pos_i by one measure, d by the other: measure only the chosen viewpoints.
      const auto pos =
          nearest.NearestPerGroup(current, candidates, owner, remaining.size(), nullptr);
      std::vector<Eigen::Vector2d> chosen_points;
      std::vector<size_t> chosen_group, point_of;
      for (size_t r = 0; r < remaining.size(); ++r) {
        if (!pos[r].point) continue;
        chosen_points.push_back(candidates[*pos[r].point]);
        chosen_group.push_back(r);
        point_of.push_back(*pos[r].point);
      }
      const auto measured =
          distance.NearestPerGroup(current, chosen_points, chosen_group, remaining.size(), &bonus);
      near.assign(remaining.size(), {});
      for (size_t r = 0; r < remaining.size(); ++r) {
        near[r] = measured[r];
        if (measured[r].point) near[r].point = point_of[*measured[r].point];
      }
    }
    std::optional<size_t> chosen;  // index into remaining
    double chosen_cost = -std::numeric_limits<double>::infinity();
    for (size_t r = 0; r < remaining.size(); ++r) {
      if (!near[r].point) continue;
      const double c = Cost(options.cost, prob[remaining[r]], near[r].distance_m, options.weight);
      if (!chosen || c > chosen_cost) {
        chosen = r;
        chosen_cost = c;
      }
    }
    if (!chosen) {
      for (size_t i : remaining) plan.omitted.push_back({i, OmitReason::kUnreachable});
      break;
    }
    const size_t k = *near[*chosen].point;
    PlanStep step;
    step.location = remaining[*chosen];
    step.viewpoint = candidates[k];
    step.distance_m = near[*chosen].distance_m;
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
