#include <google/protobuf/util/time_util.h>

#include <nlohmann/json.hpp>

#include "convert.hpp"
#include "seekd/planner/strategy.hpp"

namespace seekd::server {

v1::PriorCategory ToProto(PriorCategory category) {
  switch (category) {
    case PriorCategory::kGuaranteed:
      return v1::GUARANTEED;
    case PriorCategory::kLikely:
      return v1::LIKELY;
    case PriorCategory::kUnlikely:
      return v1::UNLIKELY;
    case PriorCategory::kImpossible:
      return v1::IMPOSSIBLE;
  }
  return v1::PRIOR_CATEGORY_UNSPECIFIED;
}

void ToProto(const storage::MapRecord& in, v1::Map* out) {
  out->set_id(in.id);
  out->set_name(in.name);
  out->set_resolution(in.info.resolution);
  out->mutable_origin()->set_x(in.info.origin_x);
  out->mutable_origin()->set_y(in.info.origin_y);
  out->mutable_origin()->set_yaw(in.info.origin_yaw);
  out->set_width(static_cast<std::uint32_t>(in.info.width));
  out->set_height(static_cast<std::uint32_t>(in.info.height));
  out->set_free_cells(in.counts.free);
  out->set_occupied_cells(in.counts.occupied);
  out->set_unknown_cells(in.counts.unknown);
  out->set_occupied_thresh(in.yaml.occupied_thresh);
  out->set_free_thresh(in.yaml.free_thresh);
  out->set_negate(in.yaml.negate);
  out->set_mode(std::string(maps::ToString(in.yaml.mode)));
  google::protobuf::Timestamp ts;
  if (google::protobuf::util::TimeUtil::FromString(in.created_at, &ts)) {
    *out->mutable_create_time() = ts;
  }
  out->set_location_count(static_cast<std::uint32_t>(in.location_count));
}

namespace {

void PolygonToProto(const maps::Polygon& polygon,
                    google::protobuf::RepeatedPtrField<v1::Point2D>* out) {
  for (const auto& v : polygon) {
    auto* p = out->Add();
    p->set_x(v.x());
    p->set_y(v.y());
  }
}

void PriorsToProto(const std::map<std::string, PriorCategory>& priors,
                   google::protobuf::Map<std::string, v1::PriorCategory>* out) {
  for (const auto& [object, category] : priors) (*out)[object] = ToProto(category);
}

}  // namespace

void ToProto(const storage::LocationRecord& in, v1::Location* out) {
  out->set_id(in.id);
  out->set_map_id(in.map_id);
  out->set_name(in.spec.name);
  out->set_height_m(in.spec.height_m);
  PolygonToProto(in.spec.polygon, out->mutable_polygon());
  PriorsToProto(in.spec.priors, out->mutable_priors());
  for (const auto& level : in.spec.levels) {
    auto* l = out->add_levels();
    l->set_height_m(level.height_m);
    PolygonToProto(level.polygon, l->mutable_polygon());
    for (const int side : level.open_sides) l->add_open_sides(side);
    PriorsToProto(level.priors, l->mutable_priors());
  }
}

void ToProto(const storage::ObjectRecord& in, v1::Object* out) {
  out->set_id(in.id);
  out->set_name(in.name);
  for (const auto& c : in.categories) out->add_categories(c);
}

void ToProto(const storage::PriorRecord& in, v1::Prior* out) {
  out->set_location_id(in.location_id);
  out->set_location_name(in.location_name);
  out->set_map_id(in.map_id);
  out->set_object(in.object);
  out->set_category(ToProto(in.category));
}

std::string MakePageToken(std::optional<std::int64_t> after_row) {
  return after_row ? "p" + std::to_string(*after_row) : std::string();
}

}  // namespace seekd::server

namespace seekd::server {
namespace {

void SetPoint(const Eigen::Vector2d& in, v1::Point2D* out) {
  out->set_x(in.x());
  out->set_y(in.y());
}

v1::DistanceKind DistanceToProto(DistanceKind kind) {
  return kind == DistanceKind::kPath ? v1::PATH : v1::EUCLIDEAN;
}

v1::CostFunction CostToProto(planner::CostFunction cost) {
  switch (cost) {
    case planner::CostFunction::kNormal:
      return v1::NORMAL;
    case planner::CostFunction::kWeighted:
      return v1::WEIGHTED;
    case planner::CostFunction::kQuadratic:
      return v1::QUADRATIC;
    case planner::CostFunction::kExpectedTime:
      return v1::EXPECTED_TIME;
  }
  return v1::COST_FUNCTION_UNSPECIFIED;
}

// The steps, the omitted locations and every location's candidate viewpoints.
void StepsToProto(const PlanOutcome& in, v1::SearchPlan* out) {
  for (const auto& step : in.plan.steps) {
    const auto& location = in.locations[step.location];
    auto* s = out->add_steps();
    s->set_location_id(location.id);
    s->set_location_name(location.spec.name);
    SetPoint(step.viewpoint, s->mutable_viewpoint());
    s->set_distance_m(step.distance_m);
    s->set_travel_time_s(step.travel_time_s);
    s->set_location_value(step.prob);
    s->set_cost(step.cost);
    for (const auto& p : step.route) SetPoint(p, s->add_route());
  }
  for (const auto& omitted : in.plan.omitted) {
    auto* o = out->add_omitted();
    o->set_location_id(in.locations[omitted.location].id);
    o->set_location_name(in.locations[omitted.location].spec.name);
    o->set_reason(std::string(planner::ToString(omitted.reason)));
  }
  for (size_t i = 0; i < in.locations.size(); ++i) {
    auto* c = out->add_candidates();
    c->set_location_id(in.locations[i].id);
    for (const auto& v : in.candidates[i]) SetPoint(v, c->add_viewpoints());
  }
}

// The parameters the plan was made with, the defaults filled in.
void ParametersToProto(const PlanRequest& request, bool expected, v1::PlanParameters* p) {
  p->set_robot_radius_m(request.costmap.robot_radius_m);
  p->set_thresh_min_m(request.viewpoints.thresh_min_m);
  p->set_thresh_max_m(request.viewpoints.thresh_max_m);
  p->set_candidates_per_location(request.viewpoints.candidates);
  p->set_speed_mps(request.speed_mps);
  p->set_weight(request.weight);
  p->set_seed(request.seed);
  p->set_nearest_by(DistanceToProto(request.nearest_by));
  p->set_unknown_is_free(!request.costmap.unknown_is_blocked);
  p->set_level_seen_share(request.strategy_options.level_seen_share);
  if (expected) {
    p->set_time_budget_s(request.time_budget_s);
    p->set_detection_probability(request.detector.detection);
    p->set_false_alarm_rate(request.detector.false_alarm);
    auto* c = p->mutable_probabilities();
    c->set_unlikely(request.probabilities.unlikely);
    c->set_likely(request.probabilities.likely);
    c->set_guaranteed(request.probabilities.guaranteed);
    c->set_elsewhere(request.probabilities.elsewhere);
  }
}

}  // namespace

void ToProto(const PlanRequest& request, const PlanOutcome& in, v1::SearchPlan* out) {
  out->set_map_id(in.map.id);
  for (const auto& t : in.targets) out->add_targets(t);
  out->set_cost_function(CostToProto(request.cost));
  // The expected-time planner measures travel along paths whatever was asked (see planning.cpp).
  out->set_distance(in.expected ? (in.expected_by_path ? v1::PATH : v1::EUCLIDEAN)
                                : DistanceToProto(request.distance));
  StepsToProto(in, out);
  out->set_total_distance_m(in.plan.total_distance_m);
  out->set_total_time_s(in.plan.total_time_s);
  ParametersToProto(request, in.expected.has_value(), out->mutable_parameters());
  if (!in.expected) return;
  for (size_t t = 0; t < in.targets.size(); ++t) {
    auto* e = out->add_expected();
    e->set_object(in.targets[t]);
    e->set_expected_time_s(in.expected->target_expected_s[t]);
    e->set_probability(in.expected->target_found[t]);
  }
  out->set_expected_time_s(in.expected->expected_s);
  out->set_within_budget(in.expected->within_budget);
  out->set_optimal(in.expected->optimal);
}

void ToProto(const PlanRequest& request, const std::vector<PlanOutcome>& plans,
             v1::SearchPlan* out) {
  ToProto(request, plans.front(), out);
  out->clear_steps();
  out->clear_expected();
  double expected = 0, longest = 0, metres = 0;
  for (const auto& plan : plans) {
    v1::SearchPlan one;
    StepsToProto(plan, &one);
    v1::RobotShare* share = out->add_shares();
    *share->mutable_steps() = std::move(*one.mutable_steps());
    share->set_expected_time_s(plan.expected ? plan.expected->expected_s : 0);
    share->set_total_time_s(plan.plan.total_time_s);
    expected += share->expected_time_s();
    longest = std::max(longest, plan.plan.total_time_s);
    metres += plan.plan.total_distance_m;
  }
  out->set_expected_time_s(expected);
  out->set_total_time_s(longest);
  out->set_total_distance_m(metres);
  out->set_optimal(false);  // each share's order may be; the split is not reported as proven
}

}  // namespace seekd::server

namespace seekd::server {

void ToProto(const storage::SearchRecord& in, v1::Search* out) {
  out->set_id(in.id);
  out->set_map_id(in.map_id);
  out->set_robot_id(in.robot_id);
  for (const auto& t : in.targets) out->add_targets(t);
  out->set_strategy(in.strategy == "precomputed-points" ? v1::PRECOMPUTED_POINTS
                                                        : v1::STEP_BY_STEP);
  const auto cost =
      planner::ParseCostFunction(in.cost_function).value_or(planner::CostFunction::kNormal);
  out->set_cost_function(static_cast<v1::CostFunction>(static_cast<int>(cost) + 1));
  out->set_state(static_cast<v1::SearchState>(static_cast<int>(in.state) + 1));
  for (const auto& f : in.found) out->add_found(f);
  out->set_message(in.message);
  google::protobuf::Timestamp ts;
  if (google::protobuf::util::TimeUtil::FromString(in.created_at, &ts))
    *out->mutable_create_time() = ts;
  if (!in.finished_at.empty() &&
      google::protobuf::util::TimeUtil::FromString(in.finished_at, &ts)) {
    *out->mutable_finish_time() = ts;
  }
  out->set_last_sequence(in.last_sequence);
  out->set_started_by(in.started_by);
  out->set_cancelled_by(in.cancelled_by);
  const auto request = nlohmann::json::parse(in.request_json, nullptr, false);
  if (request.is_object() && request.contains("robots") && request["robots"].is_array()) {
    for (const auto& r : request["robots"])
      if (r.is_string()) out->add_robots(r.get<std::string>());
  } else {
    out->add_robots(in.robot_id);
  }
  const auto unsearched = nlohmann::json::parse(in.unsearched_json, nullptr, false);
  if (unsearched.is_array()) {
    for (const auto& u : unsearched) {
      if (!u.is_object()) continue;
      auto* o = out->add_unsearched();
      o->set_location_id(u.value("location_id", ""));
      o->set_location_name(u.value("location_name", ""));
      o->set_reason(u.value("reason", ""));
      o->set_attempts(u.value("attempts", 0));
    }
  }
}

void ToProto(const RobotStatus& in, v1::Robot* out) {
  out->set_id(in.id);
  out->set_adapter(in.adapter);
  out->set_state(!in.current_search.empty() ? v1::BUSY
                 : in.unavailable.empty()   ? v1::IDLE
                                            : v1::UNAVAILABLE);
  out->set_current_search(in.current_search);
  out->set_message(in.unavailable);
  if (in.pose) {
    out->mutable_pose()->set_x(in.pose->x);
    out->mutable_pose()->set_y(in.pose->y);
    out->mutable_pose()->set_yaw(in.pose->yaw);
  }
}

}  // namespace seekd::server
