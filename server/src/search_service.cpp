#include <spdlog/spdlog.h>

#include <chrono>

#include "convert.hpp"
#include "services.hpp"
#include "status_mapping.hpp"

namespace seekd::server {

grpc::Status SearchServiceImpl::PlanSearch(grpc::ServerContext*,
                                           const v1::PlanSearchRequest* request,
                                           v1::SearchPlan* response) {
  const auto started = std::chrono::steady_clock::now();
  auto plan_request = FromProto(*request);
  if (!plan_request.ok()) return ToGrpc(plan_request.status());
  auto outcome = MakePlan(db_, costmaps_, *plan_request);
  if (!outcome.ok()) return ToGrpc(outcome.status());
  ToProto(*plan_request, *outcome, response);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  spdlog::info(
      "plan made: map={} targets={} cost={} steps={} omitted={} distance={:.2f} m in {:.1f} ms",
      outcome->map.id, fmt::join(outcome->targets, ","), planner::ToString(plan_request->cost),
      outcome->plan.steps.size(), outcome->plan.omitted.size(), outcome->plan.total_distance_m, ms);
  return grpc::Status::OK;
}

}  // namespace seekd::server
