#pragma once
// Planning a search, apart from where the home is kept: a World loaded once per search (map,
// costmap, locations, priors, each location's viewpoint candidates), the progress the search
// has made, and one plan on them (the paper's greedy planner, or the expected-time planner).

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/maps/costmap.hpp"
#include "seekd/maps/viewpoints.hpp"
#include "seekd/maps/visibility.hpp"
#include "seekd/planner/belief.hpp"
#include "seekd/planner/expected_time.hpp"
#include "seekd/planner/field_cache.hpp"
#include "seekd/planner/greedy.hpp"
#include "seekd/planner/learning.hpp"
#include "seekd/planner/strategy.hpp"
#include "seekd/storage/records.hpp"

namespace seekd::search {

// Where the expected-time planner's probabilities come from.
enum class PriorSource { kAnnotated, kLearned };

enum class DistanceKind { kEuclidean, kPath };

struct PlanRequest {
  std::string map;                   // id or name
  std::vector<std::string> targets;  // object names or ids
  Eigen::Vector2d start{0, 0};       // m
  planner::CostFunction cost = planner::CostFunction::kNormal;
  DistanceKind distance = DistanceKind::kEuclidean;
  DistanceKind nearest_by = DistanceKind::kEuclidean;
  maps::CostmapOptions costmap;
  maps::ViewpointOptions viewpoints;
  double speed_mps = 0.3;
  double angular_rps = 0.8;  // how fast the robot turns, for the search durations
  double weight = 0.6;
  std::uint64_t seed = 1;
  // kExpectedTime only:
  planner::ProbabilityTable probabilities;
  planner::DetectorModel detector;  // for the belief updates of a search
  // The probabilities from the annotated categories, or learned from the memory of searches.
  PriorSource priors = PriorSource::kLearned;
  planner::LearningOptions learning;
  double now_s = 0;          // Unix seconds: how old the memory is
  double time_budget_s = 0;  // > 0: maximise the probability found within it
  planner::Strategy strategy = planner::Strategy::kStepByStep;  // for the search durations
  planner::StrategyOptions strategy_options;
  // The robot's camera: with it (and strategy_options.look_at_levels), a location with levels
  // keeps the viewpoint candidates that see each of its levels best, and its search time counts
  // a look per level.
  std::optional<maps::CameraModel> camera;
};

// What a search has learnt as it runs, kept apart from what it was asked.
struct SearchProgress {
  // Locations already searched, left out of the plan.
  std::set<std::string> exclude_location_ids;
  // Viewpoints the robot failed to reach, by location id: candidates within 0.5 m of them are
  // dropped (unless that leaves the location none), so that a retry comes from elsewhere.
  std::map<std::string, std::vector<Eigen::Vector2d>> avoid_viewpoints;
  // The belief after each look: location id -> P(target k there), in the targets' order. When
  // empty, the world's probabilities.
  planner::BeliefTable belief;
};

// What a search plans on, loaded once: the map, the targets (by name), the costmap, every
// location of the map, and for kExpectedTime P(target k at location) from the priors; each
// location's viewpoint candidates are generated at their first plan and kept.
struct World {
  storage::MapRecord map;
  std::vector<std::string> targets;
  std::shared_ptr<const maps::Costmap> costmap;
  std::vector<storage::LocationRecord> locations;
  planner::BeliefTable probabilities;
  // (location id, the start's connected component) -> candidates
  std::map<std::pair<std::string, std::int32_t>, std::vector<Eigen::Vector2d>> viewpoints;
};

struct PlanOutcome {
  storage::MapRecord map;
  std::vector<std::string> targets;  // object names
  std::vector<storage::LocationRecord> locations;
  std::vector<std::vector<Eigen::Vector2d>> candidates;  // per location
  planner::Plan plan;
  std::shared_ptr<const maps::Costmap> costmap;
  // kExpectedTime: the expectations, and P(target k at location) for every location of the map
  // (visited ones too), by location id.
  std::optional<planner::ExpectedTimePlan> expected;
  bool expected_by_path = true;  // travel measured along paths (else straight lines)
  planner::BeliefTable probabilities;
};

// Costmaps of immutable maps, kept for reuse by (map, robot radius, unknown handling).
class CostmapCache {
 public:
  explicit CostmapCache(size_t capacity = 8) : capacity_(capacity) {}
  std::shared_ptr<const maps::Costmap> Get(const std::string& map_id,
                                           const maps::CostmapOptions& options,
                                           const std::function<Result<maps::OccupancyGrid>()>& load,
                                           Status* status);
  // The distance fields kept for a costmap this cache holds (a fresh cache for one it does
  // not): planning by expected time asks for the same fields on every plan.
  std::shared_ptr<planner::FieldCache> FieldsFor(
      const std::shared_ptr<const maps::Costmap>& costmap);
  static constexpr std::size_t kFieldBytesPerCostmap = 32u << 20;

 private:
  size_t capacity_;
  std::map<const maps::Costmap*, std::shared_ptr<planner::FieldCache>> fields_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const maps::Costmap>> entries_;
  std::vector<std::string> order_;  // least recently used first
};

// Checks every parameter; INVALID_ARGUMENT naming the first one out of range.
[[nodiscard]] Status ValidatePlanRequest(const PlanRequest& request);

// OK, or INVALID_ARGUMENT when `start` lies outside the map.
[[nodiscard]] Status CheckStartOnMap(const storage::MapRecord& map, const Eigen::Vector2d& start);

// The connected component of `start` on the world's costmap (built for a robot of
// `robot_radius_m`): INVALID_ARGUMENT for a start off the map, FAILED_PRECONDITION for one in an
// obstacle (or closer than the robot radius to one).
[[nodiscard]] Result<std::int32_t> StartComponent(const World& world, const Eigen::Vector2d& start,
                                                  double robot_radius_m);

// A plan on `world` from `start` (the request's for a first plan; where the robot stands for a
// replan), leaving out what `progress` has searched. INVALID_ARGUMENT for a start off the map;
// FAILED_PRECONDITION for a start in an obstacle or one that reaches no location.
[[nodiscard]] Result<PlanOutcome> PlanOn(World& world, CostmapCache& cache,
                                         const PlanRequest& request, const Eigen::Vector2d& start,
                                         const SearchProgress& progress = {});

// The most robots one search (or one plan) is for.
inline constexpr size_t kMaxTeam = 8;

// How one robot moves and sees: its travel times and search durations, and the belief after
// its looks. The robots of one search may each have their own.
struct RobotPace {
  double speed_mps = 0.3;
  double angular_rps = 0.8;
  planner::DetectorModel detector;
  static RobotPace Of(const PlanRequest& request);
};

// The request with the robot's pace in place of its own.
PlanRequest WithPace(PlanRequest request, const RobotPace& pace);

// A robot's own pace, as far as its configuration (or its simulator) gives it.
struct OwnPace {
  std::optional<double> speed_mps;
  std::optional<double> angular_rps;
  // P(seen | there) of one search of a location, and P(reported | not there).
  std::optional<planner::DetectorModel> detector;
  bool known() const { return speed_mps || angular_rps || detector; }
  // Its pace, the request's where it gives none.
  RobotPace Over(const PlanRequest& request) const;
};

// One robot of a search on several, as the split sees it: where it will be free next, its own
// progress (what it may not be sent to, and the viewpoints it failed to reach) and its pace.
struct TeamMember {
  Eigen::Vector2d start{0, 0};
  SearchProgress progress;
  RobotPace pace;
};

// The split of the locations left between the robots of a kExpectedTime search: for each
// member, the ids of its share, minimising the sum over the targets of the expected time to find
// them (planner/team.hpp, on `belief`). Each member's times are at its own pace; its search of a
// location counts 1 / d times as long, d its detection probability over the team's best (a
// detector that sees a target with probability d needs 1 / d searches of a location on average
// to see it there), so that equal detectors give the plain objective. Exact up to 10 locations,
// else the heuristic within its budget; a location no member may plan is in no share. A member
// whose start is in an obstacle gets none.
[[nodiscard]] std::vector<std::set<std::string>> SplitBetween(
    World& world, CostmapCache& cache, const PlanRequest& request,
    const std::vector<TeamMember>& members, const planner::BeliefTable& belief);

// A kExpectedTime plan for several robots at once: the split of the locations between them
// (SplitBetween), then each robot's share in its own order from its start, at its pace (the
// request's for a robot without one). INVALID_ARGUMENT for another cost function or a start
// off the map, FAILED_PRECONDITION for a start in an obstacle, each naming starts[i].
[[nodiscard]] Result<std::vector<PlanOutcome>> PlanTeam(World& world, CostmapCache& cache,
                                                        const PlanRequest& request,
                                                        const std::vector<Eigen::Vector2d>& starts,
                                                        const std::vector<RobotPace>& paces = {});

}  // namespace seekd::search
