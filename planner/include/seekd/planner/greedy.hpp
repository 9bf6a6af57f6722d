#pragma once
// The paper's greedy visiting order: from the current position pick the location with the
// highest cost value, move to its viewpoint, recompute, until every location worth visiting is
// ordered.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "seekd/core/prior.hpp"
#include "seekd/planner/cost.hpp"

namespace seekd::planner {

// For one group of points (a location's viewpoints): the nearest one from where the robot is.
struct GroupNearest {
  std::optional<size_t> point;  // index into the points; nullopt when none was found
  double distance_m = 0;
  bool pruned = false;  // left out because it provably cannot maximise bonus - distance
};

// Distances from one point to many, m.
class DistanceOracle {
 public:
  virtual ~DistanceOracle() = default;
  // nullopt where a point cannot be reached.
  virtual std::vector<std::optional<double>> From(const Eigen::Vector2d& from,
                                                  const std::vector<Eigen::Vector2d>& to) = 0;
  // Per group g (points[k] belongs to group_of[k] < groups), the nearest point. With `bonus`
  // (one value per group), the oracle may stop early and mark pruned every group it has not
  // reached that provably cannot maximise bonus[g] - distance; an unpruned group with no point
  // is unreachable. The default measures everything with From().
  virtual std::vector<GroupNearest> NearestPerGroup(const Eigen::Vector2d& from,
                                                    const std::vector<Eigen::Vector2d>& points,
                                                    const std::vector<size_t>& group_of,
                                                    size_t groups,
                                                    const std::vector<double>* bonus);
  // The route between two points, for display; by default the straight segment.
  virtual std::vector<Eigen::Vector2d> Route(const Eigen::Vector2d& from,
                                             const Eigen::Vector2d& to) {
    return {from, to};
  }
};

// Straight-line distance (eq. 2.2), as in the paper.
class EuclideanOracle final : public DistanceOracle {
 public:
  std::vector<std::optional<double>> From(const Eigen::Vector2d& from,
                                          const std::vector<Eigen::Vector2d>& to) override;
};

struct PlanInput {
  std::string id;
  std::string name;
  std::vector<PriorCategory> target_categories;  // one per target, in the targets' order
  std::vector<Eigen::Vector2d> viewpoints;       // candidate points near the location, m
};

struct GreedyOptions {
  CostFunction cost = CostFunction::kNormal;
  double weight = 0.6;     // for kWeighted
  double speed_mps = 0.3;  // m/s, for the travel time estimate
};

struct PlanStep {
  size_t location = 0;  // index into the inputs
  Eigen::Vector2d viewpoint{0, 0};
  double distance_m = 0;  // from the previous position (the start for the first step)
  double travel_time_s = 0;
  double prob = 0;                     // prob_i under the cost function
  double cost = 0;                     // the cost value that chose this step
  std::vector<Eigen::Vector2d> route;  // from the previous position to the viewpoint
};

enum class OmitReason {
  kAllImpossible,  // every target is impossible there: prob_i = 0
  kNoViewpoint,    // no candidate viewpoint was found (no free, reachable point in the band)
  kUnreachable,    // viewpoints exist but none can be reached from where the robot would be
};
std::string_view ToString(OmitReason r);

struct OmittedLocation {
  size_t location = 0;
  OmitReason reason = OmitReason::kAllImpossible;
};

struct Plan {
  std::vector<PlanStep> steps;
  std::vector<OmittedLocation> omitted;
  double total_distance_m = 0;
  double total_time_s = 0;
};

// Orders the locations greedily from `start`. At each step pos_i is the viewpoint of location i
// nearest to the current position under `nearest` (the paper: Euclidean) and d is measured by
// `distance` (the same oracle, or path length). Ties on the cost go to the earlier input.
Plan PlanGreedy(const std::vector<PlanInput>& inputs, const Eigen::Vector2d& start,
                const GreedyOptions& options, DistanceOracle& distance, DistanceOracle& nearest);

}  // namespace seekd::planner
