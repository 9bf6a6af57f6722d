#include <charconv>
#include <cmath>

#include "convert.hpp"

namespace seekd::server {

Result<PriorCategory> FromProto(v1::PriorCategory category, std::string_view object) {
  switch (category) {
    case v1::GUARANTEED:
      return PriorCategory::kGuaranteed;
    case v1::LIKELY:
      return PriorCategory::kLikely;
    case v1::UNLIKELY:
      return PriorCategory::kUnlikely;
    case v1::IMPOSSIBLE:
      return PriorCategory::kImpossible;
    default:
      break;
  }
  return Status::InvalidArgument("prior for " + Quoted(object) +
                                 " needs a category: GUARANTEED, LIKELY, UNLIKELY or IMPOSSIBLE");
}

namespace {

maps::Polygon PolygonFromProto(const google::protobuf::RepeatedPtrField<v1::Point2D>& points) {
  maps::Polygon polygon;
  for (const auto& p : points) polygon.emplace_back(p.x(), p.y());
  return maps::Normalised(std::move(polygon));
}

Result<std::map<std::string, PriorCategory>> PriorsOf(
    const google::protobuf::Map<std::string, v1::PriorCategory>& priors) {
  std::map<std::string, PriorCategory> out;
  for (const auto& [object, category] : priors) {
    SEEKD_ASSIGN_OR_RETURN(out[object], FromProto(category, object));
  }
  return out;
}

Result<maps::LevelSpec> LevelFromProto(const v1::LocationLevel& in) {
  maps::LevelSpec level;
  level.height_m = in.height_m();
  level.polygon = PolygonFromProto(in.polygon());
  level.open_sides.assign(in.open_sides().begin(), in.open_sides().end());
  SEEKD_ASSIGN_OR_RETURN(level.priors, PriorsOf(in.priors()));
  return level;
}

}  // namespace

Result<maps::LocationSpec> FromProto(const v1::Location& in) {
  maps::LocationSpec spec;
  spec.name = in.name();
  spec.height_m = in.height_m();
  spec.polygon = PolygonFromProto(in.polygon());
  SEEKD_ASSIGN_OR_RETURN(spec.priors, PriorsOf(in.priors()));
  for (int i = 0; i < in.levels_size(); ++i) {
    auto level = LevelFromProto(in.levels(i));
    if (!level.ok()) return level.status().WithPrefix("levels[" + std::to_string(i) + "]");
    spec.levels.push_back(std::move(level).value());
  }
  return spec;
}

Result<storage::PageRequest> PageFromProto(int page_size, const std::string& token) {
  if (page_size < 0 || page_size > 1000) {
    return Status::InvalidArgument("page_size must lie in [0, 1000] (0 means 50), got " +
                                   std::to_string(page_size));
  }
  storage::PageRequest page;
  page.limit = page_size == 0 ? 50 : page_size;
  if (!token.empty()) {
    std::int64_t row = 0;
    const char* begin = token.data() + 1;
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(begin, end, row);
    if (token[0] != 'p' || ec != std::errc() || ptr != end || row < 0) {
      return Status::InvalidArgument("page_token is not one this server issued");
    }
    page.after_row = row;
  }
  return page;
}

}  // namespace seekd::server

namespace seekd::server {
namespace {

Result<DistanceKind> DistanceFromProto(v1::DistanceKind kind, std::string_view field) {
  switch (kind) {
    case v1::DISTANCE_KIND_UNSPECIFIED:
    case v1::EUCLIDEAN:
      return DistanceKind::kEuclidean;
    case v1::PATH:
      return DistanceKind::kPath;
    default:
      break;
  }
  return Status::InvalidArgument(std::string(field) + " must be EUCLIDEAN or PATH");
}

Result<planner::Strategy> StrategyFromProto(v1::Strategy strategy) {
  switch (strategy) {
    case v1::STRATEGY_UNSPECIFIED:
    case v1::STEP_BY_STEP:
      return planner::Strategy::kStepByStep;
    case v1::PRECOMPUTED_POINTS:
      return planner::Strategy::kPrecomputedPoints;
    case v1::VISIT_ONLY:
      return planner::Strategy::kVisitOnly;
    default:
      break;
  }
  return Status::InvalidArgument("strategy must be STEP_BY_STEP, PRECOMPUTED_POINTS or VISIT_ONLY");
}

Result<PriorSource> PriorsFromProto(v1::Priors p) {
  switch (p) {
    case v1::PRIORS_UNSPECIFIED:
    case v1::LEARNED:
      return PriorSource::kLearned;
    case v1::ANNOTATED:
      return PriorSource::kAnnotated;
    default:
      return Status::InvalidArgument("parameters.priors must be LEARNED or ANNOTATED");
  }
}

}  // namespace

planner::LearningOptions FromProto(const v1::Learning& in) {
  planner::LearningOptions o;
  if (in.has_half_life_s()) o.half_life_s = in.half_life_s();
  if (in.has_prior_strength()) o.prior_strength = in.prior_strength();
  if (in.has_recency()) o.recency = in.recency();
  if (in.has_recency_half_life_s()) o.recency_half_life_s = in.recency_half_life_s();
  return o;
}

Result<PlanRequest> FromProto(const v1::PlanSearchRequest& in) {
  PlanRequest r;
  r.map = in.map();
  r.targets.assign(in.targets().begin(), in.targets().end());
  r.start = {in.start().x(), in.start().y()};
  switch (in.cost_function()) {
    case v1::COST_FUNCTION_UNSPECIFIED:
    case v1::NORMAL:
      r.cost = planner::CostFunction::kNormal;
      break;
    case v1::WEIGHTED:
      r.cost = planner::CostFunction::kWeighted;
      break;
    case v1::QUADRATIC:
      r.cost = planner::CostFunction::kQuadratic;
      break;
    case v1::EXPECTED_TIME:
      r.cost = planner::CostFunction::kExpectedTime;
      break;
    default:
      return Status::InvalidArgument(
          "cost_function must be NORMAL, WEIGHTED, QUADRATIC or EXPECTED_TIME");
  }
  SEEKD_ASSIGN_OR_RETURN(auto strategy, StrategyFromProto(in.strategy()));
  r.strategy = strategy;
  SEEKD_ASSIGN_OR_RETURN(auto distance, DistanceFromProto(in.distance(), "distance"));
  r.distance = distance;
  const v1::PlanParameters& p = in.parameters();
  SEEKD_ASSIGN_OR_RETURN(auto nearest, DistanceFromProto(p.nearest_by(), "parameters.nearest_by"));
  r.nearest_by = nearest;
  if (p.robot_radius_m() != 0) r.costmap.robot_radius_m = p.robot_radius_m();
  r.costmap.unknown_is_blocked = !p.unknown_is_free();
  if (p.thresh_min_m() != 0) r.viewpoints.thresh_min_m = p.thresh_min_m();
  if (p.thresh_max_m() != 0) r.viewpoints.thresh_max_m = p.thresh_max_m();
  if (p.candidates_per_location() != 0) r.viewpoints.candidates = p.candidates_per_location();
  if (p.speed_mps() != 0) r.speed_mps = p.speed_mps();
  if (p.weight() != 0) r.weight = p.weight();
  if (p.seed() != 0) r.seed = p.seed();
  if (p.time_budget_s() != 0) r.time_budget_s = p.time_budget_s();
  if (p.detection_probability() != 0) r.detector.detection = p.detection_probability();
  if (p.false_alarm_rate() != 0) r.detector.false_alarm = p.false_alarm_rate();
  if (p.level_seen_share() != 0) r.strategy_options.level_seen_share = p.level_seen_share();
  const v1::CategoryProbabilities& c = p.probabilities();
  if (c.unlikely() != 0) r.probabilities.unlikely = c.unlikely();
  if (c.likely() != 0) r.probabilities.likely = c.likely();
  if (c.guaranteed() != 0) r.probabilities.guaranteed = c.guaranteed();
  if (c.elsewhere() != 0) r.probabilities.elsewhere = c.elsewhere();
  SEEKD_ASSIGN_OR_RETURN(auto priors, PriorsFromProto(p.priors()));
  r.priors = priors;
  r.learning = FromProto(p.learning());
  return r;
}

}  // namespace seekd::server

namespace seekd::server {

Result<RecoveryOptions> FromProto(const v1::Recovery& in) {
  RecoveryOptions r;
  r.enabled = !in.disable_recoveries();
  if (in.location_attempts() != 0) r.location_attempts = in.location_attempts();
  if (in.retry_backoff_s() != 0) r.retry_backoff_s = in.retry_backoff_s();
  if (in.stuck_after() != 0) r.stuck_after = in.stuck_after();
  if (r.location_attempts < 1 || r.location_attempts > 5) {
    return Status::InvalidArgument("recovery.location_attempts must be 1 to 5");
  }
  if (!std::isfinite(r.retry_backoff_s) || r.retry_backoff_s < 0 || r.retry_backoff_s > 600) {
    return Status::InvalidArgument("recovery.retry_backoff_s must be 0 to 600 seconds");
  }
  if (r.stuck_after < 1 || r.stuck_after > 100) {
    return Status::InvalidArgument("recovery.stuck_after must be 1 to 100");
  }
  return r;
}

Result<StartRequest> FromProto(const v1::StartSearchRequest& in) {
  v1::PlanSearchRequest plan;
  plan.set_map(in.map());
  *plan.mutable_targets() = in.targets();
  *plan.mutable_start() = in.start();
  plan.set_cost_function(in.cost_function());
  plan.set_distance(in.distance());
  *plan.mutable_parameters() = in.parameters();
  plan.set_strategy(in.strategy());
  SEEKD_ASSIGN_OR_RETURN(auto plan_request, FromProto(plan));
  StartRequest r;
  r.plan = std::move(plan_request);
  r.has_start = in.has_start();
  r.start_yaw = in.start().yaw();
  if (!std::isfinite(r.start_yaw)) {
    return Status::InvalidArgument("start.yaw must be a finite number of radians");
  }
  r.robot = in.robot();
  r.robots.assign(in.robots().begin(), in.robots().end());
  for (const auto& s : in.starts()) r.starts.push_back({s.x(), s.y(), s.yaw()});
  r.strategy = r.plan.strategy;
  r.strategy_options = r.plan.strategy_options;  // the share of each level to see
  r.stop_when_found = in.stop_when_found();
  SEEKD_ASSIGN_OR_RETURN(auto recovery, FromProto(in.recovery()));
  r.recovery = recovery;
  return r;
}

}  // namespace seekd::server
