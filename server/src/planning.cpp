#include "seekd/server/planning.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "seekd/planner/path_oracle.hpp"
#include "seekd/storage/repositories.hpp"

namespace seekd::server {
namespace {

void AvoidFailedViewpoints(const PlanRequest& request, const std::string& location_id,
                           std::vector<Eigen::Vector2d>& candidates) {
  const auto failed = request.avoid_viewpoints.find(location_id);
  if (failed == request.avoid_viewpoints.end()) return;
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
  if (!in_range(r.weight, 1e-6, 100)) return Status::InvalidArgument("weight must lie in (0, 100]");
  SEEKD_RETURN_IF_ERROR(r.learning.Validate().WithPrefix("parameters.learning"));
  if (r.cost == planner::CostFunction::kExpectedTime) {
    SEEKD_RETURN_IF_ERROR(r.probabilities.Validate().WithPrefix("parameters.probabilities"));
    SEEKD_RETURN_IF_ERROR(r.detector.Validate().WithPrefix("parameters"));
    if (!in_range(r.time_budget_s, 0, 1e6))
      return Status::InvalidArgument("time_budget_s must lie in [0, 1000000] s");
  }
  return Status::Ok();
}

Result<std::vector<std::string>> ResolveTargets(storage::Database& db,
                                                const std::vector<std::string>& targets) {
  storage::ObjectRepository objects(db);
  std::vector<std::string> names;
  for (const auto& t : targets) {
    auto object = objects.Get(t);
    if (!object.ok()) {
      return Status::InvalidArgument("unknown target object '" + t +
                                     "' (seekctl object list shows the known ones)");
    }
    if (std::find(names.begin(), names.end(), object->name) != names.end()) {
      return Status::InvalidArgument("target '" + object->name + "' is named twice");
    }
    names.push_back(object->name);
  }
  return names;
}

Result<PlanOutcome> MakePlan(storage::Database& db, CostmapCache& cache,
                             const PlanRequest& request) {
  SEEKD_RETURN_IF_ERROR(ValidatePlanRequest(request));
  PlanOutcome out;
  storage::MapRepository map_repo(db);
  auto map = map_repo.Get(request.map);
  if (!map.ok()) return map.status();
  out.map = *map;

  auto targets = ResolveTargets(db, request.targets);
  if (!targets.ok()) return targets.status();
  out.targets = std::move(targets).value();

  if (!map->info.Contains(request.start)) {
    return Status::InvalidArgument("start " + Fmt(request.start) + " lies outside map '" +
                                   map->name + "'");
  }
  Status load_status;
  auto costmap = cache.Get(
      map->id, request.costmap, [&] { return map_repo.LoadGrid(map->id); }, &load_status);
  if (!costmap) return load_status;
  const auto start_cell = costmap->CellAt(request.start);
  if (!start_cell || !costmap->IsFree(*start_cell)) {
    return Status::FailedPrecondition(
        "start " + Fmt(request.start) + " is inside an obstacle or closer than the robot radius (" +
        std::to_string(request.costmap.robot_radius_m) + " m) to one");
  }
  const std::int32_t component = costmap->Components()[costmap->Index(*start_cell)];

  auto locations = storage::LocationRepository(db).ListAll(map->id);
  if (!locations.ok()) return locations.status();
  if (locations->empty()) {
    return Status::FailedPrecondition("map '" + map->name + "' has no locations to search");
  }
  // P(target at location) over the whole map, for the expected-time planner.
  const bool expected_time = request.cost == planner::CostFunction::kExpectedTime;
  if (expected_time) {
    const LearningInput learning{request.probabilities, request.detector, request.learning,
                                 request.now_s};
    for (const auto& target : out.targets) {
      auto beliefs = LearnedBeliefs(db, target, map->id, *locations, learning);
      if (!beliefs.ok()) return beliefs.status();
      for (const auto& b : beliefs->locations) {
        out.probabilities[b.location_id].push_back(
            request.priors == PriorSource::kLearned ? b.learned : b.annotated);
      }
    }
    for (const auto& [id, p] : request.belief) {
      if (p.size() == out.targets.size() && out.probabilities.count(id)) out.probabilities[id] = p;
    }
  }
  for (auto& location : *locations) {
    if (!request.exclude_location_ids.count(location.id))
      out.locations.push_back(std::move(location));
  }
  out.costmap = costmap;

  std::vector<planner::PlanInput> inputs;
  for (const auto& location : out.locations) {
    planner::PlanInput input;
    input.id = location.id;
    input.name = location.spec.name;
    for (const auto& target : out.targets) {
      const auto it = location.spec.priors.find(target);
      // No prior for a target on a location: it is not ruled out, so it counts as unlikely.
      input.target_categories.push_back(it == location.spec.priors.end() ? PriorCategory::kUnlikely
                                                                         : it->second);
    }
    std::mt19937_64 rng(LocationSeed(request.seed, location.spec.name));
    input.viewpoints = maps::GenerateViewpoints(location.spec.polygon, *costmap, component,
                                                request.viewpoints, rng);
    AvoidFailedViewpoints(request, location.id, input.viewpoints);
    out.candidates.push_back(input.viewpoints);
    inputs.push_back(std::move(input));
  }

  planner::GreedyOptions options;
  options.cost = request.cost;
  options.weight = request.weight;
  options.speed_mps = request.speed_mps;
  planner::EuclideanOracle euclidean;
  planner::PathOracle path(*costmap);
  planner::DistanceOracle& distance = request.distance == DistanceKind::kPath
                                          ? static_cast<planner::DistanceOracle&>(path)
                                          : euclidean;
  planner::DistanceOracle& nearest = request.nearest_by == DistanceKind::kPath
                                         ? static_cast<planner::DistanceOracle&>(path)
                                         : euclidean;
  if (expected_time) {
    // Travel along paths, whatever `distance` says: the model is about time (see below).
    std::vector<planner::ExpectedTimeInput> timed;
    for (size_t i = 0; i < inputs.size(); ++i) {
      planner::ExpectedTimeInput in;
      in.id = inputs[i].id;
      in.name = inputs[i].name;
      in.target_probabilities = out.probabilities.at(in.id);
      in.viewpoints = inputs[i].viewpoints;
      in.search_s =
          planner::EstimateSearchSeconds(request.strategy, request.strategy_options,
                                         out.locations[i].spec.polygon, request.speed_mps);
      timed.push_back(std::move(in));
    }
    planner::ExpectedTimeOptions et;
    et.speed_mps = request.speed_mps;
    if (request.time_budget_s > 0) {
      et.mode = planner::ExpectedTimeMode::kTimeBudget;
      et.time_budget_s = request.time_budget_s;
    }
    // One path search per location: on maps too large for that (more than 50 M cells searched
    // in all, e.g. 100 locations on 2000 x 2000 cells) travel is estimated in straight lines.
    const double cells = static_cast<double>(costmap->width()) * costmap->height();
    const bool by_path = (static_cast<double>(timed.size()) + 1) * cells <= 5e7;
    if (!by_path) {
      spdlog::info("plan on {}: {} locations on {:.0f} cells, travel times in straight lines",
                   map->id, timed.size(), cells);
    }
    out.expected_by_path = by_path;
    planner::CachedPathOracle cached(cache.FieldsFor(costmap));
    out.expected = planner::PlanExpectedTime(
        timed, request.start, et,
        by_path ? static_cast<planner::DistanceOracle&>(cached) : euclidean);
    out.plan = out.expected->plan;
  } else {
    out.plan = planner::PlanGreedy(inputs, request.start, options, distance, nearest);
  }

  const bool any_viewpoint = std::any_of(out.candidates.begin(), out.candidates.end(),
                                         [](const auto& c) { return !c.empty(); });
  if (out.plan.steps.empty() && !any_viewpoint && !out.locations.empty()) {
    return Status::FailedPrecondition("no location of map '" + map->name +
                                      "' can be reached from start " + Fmt(request.start));
  }
  return out;
}

}  // namespace seekd::server
