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

namespace {

// The viewpoints of the remaining locations, each with its owner (an index into `remaining`),
// and each location's bonus for an oracle that prunes.
struct Candidates {
  std::vector<Eigen::Vector2d> points;
  std::vector<size_t> owner;
  std::vector<double> bonus;
};

Candidates CollectCandidates(const std::vector<PlanInput>& inputs,
                             const std::vector<size_t>& remaining, const std::vector<double>& prob,
                             double prob_factor) {
  Candidates c;
  for (size_t r = 0; r < remaining.size(); ++r) {
    for (const auto& v : inputs[remaining[r]].viewpoints) {
      c.points.push_back(v);
      c.owner.push_back(r);
    }
    c.bonus.push_back(prob_factor * prob[remaining[r]]);
  }
  return c;
}

// pos_i and d(current, pos_i) for each remaining location; with two oracles, pos_i by
// `nearest` and d by `distance`, measuring only the chosen viewpoints.
std::vector<GroupNearest> NearestViewpoints(const Eigen::Vector2d& current, const Candidates& c,
                                            size_t groups, DistanceOracle& distance,
                                            DistanceOracle& nearest) {
  if (&distance == &nearest)
    return distance.NearestPerGroup(current, c.points, c.owner, groups, &c.bonus);
  const auto pos = nearest.NearestPerGroup(current, c.points, c.owner, groups, nullptr);
  std::vector<Eigen::Vector2d> chosen_points;
  std::vector<size_t> chosen_group, point_of;
  for (size_t r = 0; r < groups; ++r) {
    if (!pos[r].point) continue;
    chosen_points.push_back(c.points[*pos[r].point]);
    chosen_group.push_back(r);
    point_of.push_back(*pos[r].point);
  }
  const auto measured =
      distance.NearestPerGroup(current, chosen_points, chosen_group, groups, &c.bonus);
  std::vector<GroupNearest> near(groups);
  for (size_t r = 0; r < groups; ++r) {
    near[r] = measured[r];
    if (measured[r].point) near[r].point = point_of[*measured[r].point];
  }
  return near;
}

}  // namespace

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
    const Candidates candidates = CollectCandidates(inputs, remaining, prob, prob_factor);
    const auto near = NearestViewpoints(current, candidates, remaining.size(), distance, nearest);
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
    PlanStep step;
    step.location = remaining[*chosen];
    step.viewpoint = candidates.points[*near[*chosen].point];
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
