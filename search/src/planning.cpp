#include "seekd/search/planning.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "seekd/planner/path_oracle.hpp"
#include "seekd/planner/team.hpp"

namespace seekd::search {
namespace {

void AvoidFailedViewpoints(const SearchProgress& progress, const std::string& location_id,
                           std::vector<Eigen::Vector2d>& candidates) {
  const auto failed = progress.avoid_viewpoints.find(location_id);
  if (failed == progress.avoid_viewpoints.end()) return;
  std::vector<Eigen::Vector2d> kept;
  for (const auto& c : candidates) {
    const bool near_a_failure = std::any_of(failed->second.begin(), failed->second.end(),
                                            [&](const auto& f) { return (c - f).norm() < 0.5; });
    if (!near_a_failure) kept.push_back(c);
  }
  if (!kept.empty()) candidates = std::move(kept);
}

std::string Fmt(const Eigen::Vector2d& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}

// A location's viewpoints depend on the seed and the location's name only (FNV-1a), so adding
// a location, or exporting and re-importing them, does not move its viewpoints.
std::uint64_t LocationSeed(std::uint64_t seed, const std::string& location_name) {
  std::uint64_t h = 1469598103934665603ull ^ seed;
  for (char c : location_name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

}  // namespace

std::shared_ptr<const maps::Costmap> CostmapCache::Get(
    const std::string& map_id, const maps::CostmapOptions& options,
    const std::function<Result<maps::OccupancyGrid>()>& load, Status* status) {
  char key_buf[128];
  std::snprintf(key_buf, sizeof key_buf, "%s|%.6f|%d|%d", map_id.c_str(), options.robot_radius_m,
                options.unknown_is_blocked ? 1 : 0, options.occupied_at_least);
  const std::string key = key_buf;
  {
    std::scoped_lock lock(mutex_);
    if (auto it = entries_.find(key); it != entries_.end()) {
      order_.erase(std::find(order_.begin(), order_.end(), key));
      order_.push_back(key);
      return it->second;
    }
  }
  auto grid = load();
  if (!grid.ok()) {
    *status = grid.status();
    return nullptr;
  }
  auto costmap = std::make_shared<const maps::Costmap>(*grid, options);
  std::scoped_lock lock(mutex_);
  if (!entries_.count(key)) {
    entries_[key] = costmap;
    order_.push_back(key);
    while (order_.size() > capacity_) {
      fields_.erase(entries_[order_.front()].get());
      entries_.erase(order_.front());
      order_.erase(order_.begin());
    }
  }
  return costmap;
}

std::shared_ptr<planner::FieldCache> CostmapCache::FieldsFor(
    const std::shared_ptr<const maps::Costmap>& costmap) {
  std::scoped_lock lock(mutex_);
  const bool held = std::any_of(entries_.begin(), entries_.end(),
                                [&](const auto& e) { return e.second == costmap; });
  if (!held) return std::make_shared<planner::FieldCache>(costmap, kFieldBytesPerCostmap);
  auto& fields = fields_[costmap.get()];
  if (!fields) fields = std::make_shared<planner::FieldCache>(costmap, kFieldBytesPerCostmap);
  return fields;
}

Status ValidatePlanRequest(const PlanRequest& r) {
  if (r.map.empty()) return Status::InvalidArgument("map must name a map (id or name)");
  if (r.targets.empty()) return Status::InvalidArgument("targets must name at least one object");
  if (!std::isfinite(r.start.x()) || !std::isfinite(r.start.y())) {
    return Status::InvalidArgument("start must have finite coordinates");
  }
  auto in_range = [](double v, double lo, double hi) {
    return std::isfinite(v) && v >= lo && v <= hi;
  };
  if (!in_range(r.costmap.robot_radius_m, 0, 2)) {
    return Status::InvalidArgument("robot_radius_m must lie in [0, 2] m");
  }
  if (!in_range(r.viewpoints.thresh_min_m, 0, 10) || !in_range(r.viewpoints.thresh_max_m, 0, 10) ||
      r.viewpoints.thresh_min_m >= r.viewpoints.thresh_max_m) {
    return Status::InvalidArgument("need 0 <= thresh_min_m < thresh_max_m <= 10 m, got " +
                                   std::to_string(r.viewpoints.thresh_min_m) + " and " +
                                   std::to_string(r.viewpoints.thresh_max_m));
  }
  if (r.viewpoints.candidates < 1 || r.viewpoints.candidates > 1000) {
    return Status::InvalidArgument("candidates_per_location must lie in [1, 1000]");
  }
  if (!in_range(r.speed_mps, 1e-3, 10))
    return Status::InvalidArgument("speed_mps must lie in (0, 10] m/s");
  if (!in_range(r.angular_rps, 1e-3, 10))
    return Status::InvalidArgument("angular_rps must lie in (0, 10] rad/s");
  if (!in_range(r.weight, 1e-6, 100)) return Status::InvalidArgument("weight must lie in (0, 100]");
  if (!in_range(r.strategy_options.level_seen_share, 1e-6, 1)) {
    return Status::InvalidArgument(
        "level_seen_share must lie in (0, 1]: the share of each level's area to see");
  }
  SEEKD_RETURN_IF_ERROR(r.learning.Validate().WithPrefix("parameters.learning"));
  if (r.cost == planner::CostFunction::kExpectedTime) {
    SEEKD_RETURN_IF_ERROR(r.probabilities.Validate().WithPrefix("parameters.probabilities"));
    SEEKD_RETURN_IF_ERROR(r.detector.Validate().WithPrefix("parameters"));
    if (!in_range(r.time_budget_s, 0, 1e6))
      return Status::InvalidArgument("time_budget_s must lie in [0, 1000000] s");
  }
  return Status::Ok();
}

Status CheckStartOnMap(const storage::MapRecord& map, const Eigen::Vector2d& start) {
  if (map.info.Contains(start)) return Status::Ok();
  return Status::InvalidArgument("start " + Fmt(start) + " lies outside map '" + map.name + "'");
}

Result<std::int32_t> StartComponent(const World& world, const Eigen::Vector2d& start,
                                    double robot_radius_m) {
  SEEKD_RETURN_IF_ERROR(CheckStartOnMap(world.map, start));
  const auto start_cell = world.costmap->CellAt(start);
  if (!start_cell || !world.costmap->IsFree(*start_cell)) {
    return Status::FailedPrecondition("start " + Fmt(start) +
                                      " is inside an obstacle or closer than the robot radius (" +
                                      std::to_string(robot_radius_m) + " m) to one");
  }
  return world.costmap->Components()[world.costmap->Index(*start_cell)];
}

namespace {

// The world's probabilities, overridden by the search's own belief where it has one.
planner::BeliefTable Probabilities(const World& world, const SearchProgress& progress) {
  planner::BeliefTable out = world.probabilities;
  for (const auto& [id, p] : progress.belief) {
    if (p.size() == world.targets.size() && out.count(id)) out[id] = p;
  }
  return out;
}

bool LooksAtLevels(const PlanRequest& request, const storage::LocationRecord& location) {
  return request.camera && request.strategy_options.look_at_levels && !location.spec.levels.empty();
}

// Of a location's candidates, those from which the level seen worst (at its best pitch, facing
// the location's centre as the robot does on arrival) is seen within 0.1 of the best candidate's
// worst level: a shelf hidden from far away is searched from close by. All are kept when no
// candidate sees every level.
void KeepThoseSeeingEveryLevel(const maps::CameraModel& camera, const maps::Costmap& costmap,
                               const maps::LocationSpec& location,
                               std::vector<Eigen::Vector2d>& candidates) {
  const maps::ClearSight clear = [&](const Eigen::Vector2d& eye, const Eigen::Vector2d& p) {
    return maps::NothingBetween(costmap, location.polygon, eye, p);
  };
  const maps::LevelStack levels = maps::LevelsOf(location);
  const Eigen::Vector2d centre = maps::Centroid(location.polygon);
  std::vector<double> worst;
  for (const auto& c : candidates) {
    const Pose2D pose{c.x(), c.y(), std::atan2(centre.y() - c.y(), centre.x() - c.x())};
    double w = 1;
    for (size_t i = 0; i < levels.size(); ++i) {
      w = std::min(w, maps::BestLook(camera, pose, levels, i, 0.05, 0.05, clear).share);
    }
    worst.push_back(w);
  }
  const double best = worst.empty() ? 0 : *std::max_element(worst.begin(), worst.end());
  if (best <= 0) return;
  std::vector<Eigen::Vector2d> kept;
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (worst[k] >= best - 0.1) kept.push_back(candidates[k]);
  }
  candidates = std::move(kept);
}

// A location's viewpoint candidates from a start in `component`: generated once, then kept.
const std::vector<Eigen::Vector2d>& Viewpoints(World& world, const PlanRequest& request,
                                               const storage::LocationRecord& location,
                                               std::int32_t component) {
  auto [it, fresh] = world.viewpoints.try_emplace({location.id, component});
  if (fresh) {
    std::mt19937_64 rng(LocationSeed(request.seed, location.spec.name));
    it->second = maps::GenerateViewpoints(location.spec.polygon, *world.costmap, component,
                                          request.viewpoints, rng);
    if (LooksAtLevels(request, location)) {
      KeepThoseSeeingEveryLevel(*request.camera, *world.costmap, location.spec, it->second);
    }
  }
  return it->second;
}

// One planner input per location left to search: its categories for the targets and its
// viewpoints (kept in out.candidates).
std::vector<planner::PlanInput> MakeInputs(World& world, const PlanRequest& request,
                                           const SearchProgress& progress, std::int32_t component,
                                           PlanOutcome& out) {
  std::vector<planner::PlanInput> inputs;
  for (const auto& location : out.locations) {
    planner::PlanInput input;
    input.id = location.id;
    input.name = location.spec.name;
    // No prior for a target on a location: it is not ruled out, so it counts as unlikely; on
    // one whose levels have priors of their own, the most likely level's.
    for (const auto& target : out.targets) {
      input.target_categories.push_back(maps::PriorOn(location.spec, target));
    }
    input.viewpoints = Viewpoints(world, request, location, component);
    AvoidFailedViewpoints(progress, location.id, input.viewpoints);
    out.candidates.push_back(input.viewpoints);
    inputs.push_back(std::move(input));
  }
  return inputs;
}

// How long searching the location takes, as the expected-time planner estimates it.
double SearchSeconds(const PlanRequest& request, const storage::LocationRecord& location) {
  const auto& spec = location.spec;
  return planner::EstimateSearchSeconds(
      request.strategy, request.strategy_options, spec.polygon, request.speed_mps,
      request.angular_rps,
      LooksAtLevels(request, location) ? static_cast<int>(spec.levels.size()) : 1);
}

// Travel along paths unless the map is too large for one path search per location: more than
// 50 M cells searched in all (e.g. 100 locations on 2000 x 2000 cells) gives straight lines.
bool TravelByPath(const maps::Costmap& costmap, size_t locations) {
  const double cells = static_cast<double>(costmap.width()) * costmap.height();
  return (static_cast<double>(locations) + 1) * cells <= 5e7;
}

// The expected-time planner, on travel times along paths (whatever `distance` says: the model
// is about time) unless the map is too large for one path search per location.
void PlanExpectedTime(CostmapCache& cache, const PlanRequest& request, const Eigen::Vector2d& start,
                      const std::vector<planner::PlanInput>& inputs, PlanOutcome& out) {
  std::vector<planner::ExpectedTimeInput> timed;
  for (size_t i = 0; i < inputs.size(); ++i) {
    planner::ExpectedTimeInput in;
    in.id = inputs[i].id;
    in.name = inputs[i].name;
    in.target_probabilities = out.probabilities.at(in.id);
    in.viewpoints = inputs[i].viewpoints;
    in.search_s = SearchSeconds(request, out.locations[i]);
    timed.push_back(std::move(in));
  }
  planner::ExpectedTimeOptions et;
  et.speed_mps = request.speed_mps;
  if (request.time_budget_s > 0) {
    et.mode = planner::ExpectedTimeMode::kTimeBudget;
    et.time_budget_s = request.time_budget_s;
  }
  const bool by_path = TravelByPath(*out.costmap, timed.size());
  if (!by_path) {
    SPDLOG_INFO("plan on {}: {} locations on {} x {} cells, travel times in straight lines",
                out.map.id, timed.size(), out.costmap->width(), out.costmap->height());
  }
  out.expected_by_path = by_path;
  planner::EuclideanOracle euclidean;
  planner::CachedPathOracle cached(cache.FieldsFor(out.costmap));
  out.expected = planner::PlanExpectedTime(
      timed, start, et, by_path ? static_cast<planner::DistanceOracle&>(cached) : euclidean);
  out.plan = out.expected->plan;
}

// The paper's greedy planner, with the request's distances for the cost and the viewpoint.
void PlanGreedily(const PlanRequest& request, const Eigen::Vector2d& start,
                  const std::vector<planner::PlanInput>& inputs, PlanOutcome& out) {
  planner::GreedyOptions options;
  options.cost = request.cost;
  options.weight = request.weight;
  options.speed_mps = request.speed_mps;
  planner::EuclideanOracle euclidean;
  planner::PathOracle path(*out.costmap);
  const auto oracle = [&](DistanceKind kind) -> planner::DistanceOracle& {
    if (kind == DistanceKind::kPath) return path;
    return euclidean;
  };
  out.plan = planner::PlanGreedy(inputs, start, options, oracle(request.distance),
                                 oracle(request.nearest_by));
}

}  // namespace

RobotPace RobotPace::Of(const PlanRequest& request) {
  return {request.speed_mps, request.angular_rps, request.detector};
}

RobotPace OwnPace::Over(const PlanRequest& request) const {
  return {speed_mps.value_or(request.speed_mps), angular_rps.value_or(request.angular_rps),
          detector.value_or(request.detector)};
}

PlanRequest WithPace(PlanRequest request, const RobotPace& pace) {
  request.speed_mps = pace.speed_mps;
  request.angular_rps = pace.angular_rps;
  request.detector = pace.detector;
  return request;
}

Result<PlanOutcome> PlanOn(World& world, CostmapCache& cache, const PlanRequest& request,
                           const Eigen::Vector2d& start, const SearchProgress& progress) {
  SEEKD_ASSIGN_OR_RETURN(const std::int32_t component,
                         StartComponent(world, start, request.costmap.robot_radius_m));
  PlanOutcome out;
  out.map = world.map;
  out.targets = world.targets;
  out.costmap = world.costmap;
  const bool expected_time = request.cost == planner::CostFunction::kExpectedTime;
  if (expected_time) out.probabilities = Probabilities(world, progress);
  for (const auto& location : world.locations) {
    if (!progress.exclude_location_ids.count(location.id)) out.locations.push_back(location);
  }
  const std::vector<planner::PlanInput> inputs =
      MakeInputs(world, request, progress, component, out);
  if (expected_time) {
    PlanExpectedTime(cache, request, start, inputs, out);
  } else {
    PlanGreedily(request, start, inputs, out);
  }
  const bool any_viewpoint = std::any_of(out.candidates.begin(), out.candidates.end(),
                                         [](const auto& c) { return !c.empty(); });
  if (out.plan.steps.empty() && !any_viewpoint && !out.locations.empty()) {
    return Status::FailedPrecondition("no location of map '" + out.map.name +
                                      "' can be reached from start " + Fmt(start));
  }
  return out;
}

namespace {

// Member `m`'s times over `locations`, at its pace, each search 1 / `detection` times as long:
// none to those it may not plan.
planner::RobotTimes MemberTimes(World& world, CostmapCache& cache, const PlanRequest& team_request,
                                const TeamMember& member, double detection,
                                const std::vector<storage::LocationRecord>& locations,
                                const std::vector<double>& probability) {
  const PlanRequest request = WithPace(team_request, member.pace);
  const auto component = StartComponent(world, member.start, request.costmap.robot_radius_m);
  std::vector<planner::ExpectedTimeInput> inputs;
  for (size_t i = 0; i < locations.size(); ++i) {
    planner::ExpectedTimeInput in;
    in.id = locations[i].id;
    in.target_probabilities = {probability[i]};
    in.search_s = SearchSeconds(request, locations[i]);
    if (detection != 1) in.search_s /= detection;
    if (component.ok() && !member.progress.exclude_location_ids.count(in.id)) {
      in.viewpoints = Viewpoints(world, request, locations[i], *component);
      AvoidFailedViewpoints(member.progress, in.id, in.viewpoints);
    }
    inputs.push_back(std::move(in));
  }
  planner::EuclideanOracle euclidean;
  planner::CachedPathOracle cached(cache.FieldsFor(world.costmap));
  planner::DistanceOracle& oracle = TravelByPath(*world.costmap, locations.size())
                                        ? static_cast<planner::DistanceOracle&>(cached)
                                        : euclidean;
  return planner::RobotTimesFrom(inputs, member.start, request.speed_mps, oracle);
}

}  // namespace

std::vector<std::set<std::string>> SplitBetween(World& world, CostmapCache& cache,
                                                const PlanRequest& request,
                                                const std::vector<TeamMember>& members,
                                                const planner::BeliefTable& belief) {
  std::vector<storage::LocationRecord> locations;
  planner::TeamInstance team;
  const SearchProgress with_belief{{}, {}, belief};
  const planner::BeliefTable probabilities = Probabilities(world, with_belief);
  for (const auto& location : world.locations) {
    const bool open = std::any_of(members.begin(), members.end(), [&](const TeamMember& m) {
      return !m.progress.exclude_location_ids.count(location.id);
    });
    if (!open) continue;
    const auto& p = probabilities.at(location.id);
    locations.push_back(location);
    team.probability.push_back(std::accumulate(p.begin(), p.end(), 0.0));
  }
  double best = 0;
  for (const auto& member : members) best = std::max(best, member.pace.detector.detection);
  for (const auto& member : members) {
    team.robots.push_back(MemberTimes(world, cache, request, member,
                                      member.pace.detector.detection / best, locations,
                                      team.probability));
  }
  auto exact = planner::ExactTeamPlan(team, 10);
  const planner::TeamPlan plan = exact.ok() ? std::move(*exact) : planner::HeuristicTeamPlan(team);
  std::vector<std::set<std::string>> shares(members.size());
  for (size_t r = 0; r < plan.orders.size(); ++r) {
    for (size_t i : plan.orders[r]) shares[r].insert(locations[i].id);
  }
  return shares;
}

Result<std::vector<PlanOutcome>> PlanTeam(World& world, CostmapCache& cache,
                                          const PlanRequest& request,
                                          const std::vector<Eigen::Vector2d>& starts,
                                          const std::vector<RobotPace>& paces) {
  if (request.cost != planner::CostFunction::kExpectedTime) {
    return Status::InvalidArgument("a plan for several robots needs cost_function EXPECTED_TIME");
  }
  std::vector<TeamMember> members;
  for (size_t r = 0; r < starts.size(); ++r) {
    SEEKD_RETURN_IF_ERROR(StartComponent(world, starts[r], request.costmap.robot_radius_m)
                              .status()
                              .WithPrefix("starts[" + std::to_string(r) + "]"));
    members.push_back({starts[r], {}, r < paces.size() ? paces[r] : RobotPace::Of(request)});
  }
  const auto shares = SplitBetween(world, cache, request, members, {});
  std::vector<PlanOutcome> plans;
  for (size_t r = 0; r < starts.size(); ++r) {
    SearchProgress others;  // what the other robots search
    for (size_t k = 0; k < shares.size(); ++k) {
      if (k != r) others.exclude_location_ids.insert(shares[k].begin(), shares[k].end());
    }
    SEEKD_ASSIGN_OR_RETURN(
        auto plan, PlanOn(world, cache, WithPace(request, members[r].pace), starts[r], others));
    plans.push_back(std::move(plan));
  }
  return plans;
}

}  // namespace seekd::search
