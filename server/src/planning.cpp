#include "seekd/server/planning.hpp"

#include <algorithm>

#include "seekd/storage/repositories.hpp"

namespace seekd::server {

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

namespace {

// P(target at location) over the whole map, for the expected-time planner: the learned or the
// annotated beliefs.
Status AddProbabilities(storage::Database& db, const PlanRequest& request, World& world) {
  const LearningInput learning{request.probabilities, request.detector, request.learning,
                               request.now_s};
  for (const auto& target : world.targets) {
    SEEKD_ASSIGN_OR_RETURN(const auto beliefs,
                           LearnedBeliefs(db, target, world.map.id, world.locations, learning));
    for (const auto& b : beliefs.locations) {
      world.probabilities[b.location_id].push_back(
          request.priors == PriorSource::kLearned ? b.learned : b.annotated);
    }
  }
  return Status::Ok();
}

}  // namespace

Result<World> LoadWorld(storage::Database& db, CostmapCache& cache, const PlanRequest& request) {
  World world;
  storage::MapRepository map_repo(db);
  SEEKD_ASSIGN_OR_RETURN(world.map, map_repo.Get(request.map));
  SEEKD_ASSIGN_OR_RETURN(world.targets, ResolveTargets(db, request.targets));
  // Before the costmap is built for it.
  SEEKD_RETURN_IF_ERROR(search::CheckStartOnMap(world.map, request.start));
  Status load_status;
  world.costmap = cache.Get(
      world.map.id, request.costmap, [&] { return map_repo.LoadGrid(world.map.id); }, &load_status);
  if (!world.costmap) return load_status;
  SEEKD_RETURN_IF_ERROR(
      search::StartComponent(world, request.start, request.costmap.robot_radius_m).status());
  SEEKD_ASSIGN_OR_RETURN(world.locations, storage::LocationRepository(db).ListAll(world.map.id));
  if (world.locations.empty()) {
    return Status::FailedPrecondition("map '" + world.map.name + "' has no locations to search");
  }
  if (request.cost == planner::CostFunction::kExpectedTime)
    SEEKD_RETURN_IF_ERROR(AddProbabilities(db, request, world));
  return world;
}

Result<PlanOutcome> MakePlan(storage::Database& db, CostmapCache& cache,
                             const PlanRequest& request) {
  SEEKD_RETURN_IF_ERROR(ValidatePlanRequest(request));
  SEEKD_ASSIGN_OR_RETURN(World world, LoadWorld(db, cache, request));
  return search::PlanOn(world, cache, request, request.start);
}

Result<std::vector<PlanOutcome>> MakeTeamPlan(storage::Database& db, CostmapCache& cache,
                                              PlanRequest request,
                                              const std::vector<Eigen::Vector2d>& starts,
                                              const std::vector<search::RobotPace>& paces) {
  if (starts.size() > search::kMaxTeam) {
    return Status::InvalidArgument("a plan is for at most " + std::to_string(search::kMaxTeam) +
                                   " robots, got " + std::to_string(starts.size()) + " starts");
  }
  for (size_t r = 0; r < starts.size(); ++r) {
    request.start = starts[r];  // each start is checked as a single plan's would be
    SEEKD_RETURN_IF_ERROR(
        ValidatePlanRequest(request).WithPrefix("starts[" + std::to_string(r) + "]"));
  }
  request.start = starts[0];  // LoadWorld's errors about it give its coordinates
  SEEKD_ASSIGN_OR_RETURN(World world, LoadWorld(db, cache, request));
  return search::PlanTeam(world, cache, request, starts, paces);
}

}  // namespace seekd::server
