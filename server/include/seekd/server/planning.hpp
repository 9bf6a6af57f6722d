#pragma once
// PlanSearch's work, apart from gRPC: the world of a request loaded from the home's database;
// the planning itself is the search engine's (search/planning.hpp).

#include <string>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/search/planning.hpp"
#include "seekd/server/learned.hpp"
#include "seekd/storage/database.hpp"

namespace seekd::server {

using search::CostmapCache;
using search::DistanceKind;
using search::PlanOutcome;
using search::PlanRequest;
using search::PriorSource;
using search::SearchProgress;
using search::ValidatePlanRequest;
using search::World;

// Object names or ids -> names. INVALID_ARGUMENT for an unknown or repeated object.
[[nodiscard]] Result<std::vector<std::string>> ResolveTargets(
    storage::Database& db, const std::vector<std::string>& targets);

// The world of a request that ValidatePlanRequest accepted. NOT_FOUND for an unknown map;
// INVALID_ARGUMENT for an unknown object or a start off the map; FAILED_PRECONDITION for a
// start in an obstacle or a map without locations.
[[nodiscard]] Result<World> LoadWorld(storage::Database& db, CostmapCache& cache,
                                      const PlanRequest& request);

// PlanSearch: the request validated, its world loaded, one plan on it.
[[nodiscard]] Result<PlanOutcome> MakePlan(storage::Database& db, CostmapCache& cache,
                                           const PlanRequest& request);
// The same for several robots at once (search::PlanTeam), one plan per start.
[[nodiscard]] Result<std::vector<PlanOutcome>> MakeTeamPlan(
    storage::Database& db, CostmapCache& cache, PlanRequest request,
    const std::vector<Eigen::Vector2d>& starts, const std::vector<search::RobotPace>& paces = {});

}  // namespace seekd::server
