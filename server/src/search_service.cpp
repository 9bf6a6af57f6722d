#include <spdlog/spdlog.h>

#include <chrono>

#include "convert.hpp"
#include "seekd/storage/image_repository.hpp"
#include "seekd/storage/search_repository.hpp"
#include "services.hpp"
#include "status_mapping.hpp"
#include "watch_stream.hpp"

namespace seekd::server {

grpc::Status SearchServiceImpl::PlanSearch(grpc::ServerContext*,
                                           const v1::PlanSearchRequest* request,
                                           v1::SearchPlan* response) {
  const auto started = std::chrono::steady_clock::now();
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto plan_request, FromProto(*request));
  plan_request.now_s = executor_.calendar().NowS();
  if (request->starts_size() > 0 || request->robots_size() > 0) {
    return PlanForSeveral(*request, plan_request, response);
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto outcome, MakePlan(db_, costmaps_, plan_request));
  ToProto(plan_request, outcome, response);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  SPDLOG_INFO(
      "plan made: map={} targets={} cost={} steps={} omitted={} distance={:.2f} m in {:.1f} ms",
      outcome.map.id, fmt::join(outcome.targets, ","), planner::ToString(plan_request.cost),
      outcome.plan.steps.size(), outcome.plan.omitted.size(), outcome.plan.total_distance_m, ms);
  return grpc::Status::OK;
}

// PlanSearch with several starts: one share per robot.
grpc::Status SearchServiceImpl::PlanForSeveral(const v1::PlanSearchRequest& request,
                                               const PlanRequest& plan_request,
                                               v1::SearchPlan* response) {
  if (request.has_start()) {
    return ToGrpc(
        Status::InvalidArgument("give start for one robot or starts for several, not both"));
  }
  std::vector<Eigen::Vector2d> starts;
  for (const auto& s : request.starts()) starts.emplace_back(s.x(), s.y());
  std::vector<search::RobotPace> paces;
  if (request.robots_size() > 0) {
    if (Status s = TeamOf(request, plan_request, starts, paces); !s.ok()) return ToGrpc(s);
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto plans,
                              MakeTeamPlan(db_, costmaps_, plan_request, starts, paces));
  ToProto(plan_request, plans, response);
  SPDLOG_INFO("plan made: map={} targets={} for {} robots, expected {:.1f} s", plans[0].map.id,
              fmt::join(plans[0].targets, ","), plans.size(), response->expected_time_s());
  return grpc::Status::OK;
}

// The robots a plan is for: each one's pace and, without starts, where it stands.
Status SearchServiceImpl::TeamOf(const v1::PlanSearchRequest& request,
                                 const PlanRequest& plan_request,
                                 std::vector<Eigen::Vector2d>& starts,
                                 std::vector<search::RobotPace>& paces) {
  const size_t n = static_cast<size_t>(request.robots_size());
  if (n > search::kMaxTeam) {
    return Status::InvalidArgument("a plan is for at most " + std::to_string(search::kMaxTeam) +
                                   " robots, got " + std::to_string(n));
  }
  const bool from_poses = starts.empty();
  if (!from_poses && starts.size() != n) {
    return Status::InvalidArgument("starts must give one pose per robot: " + std::to_string(n) +
                                   " robots, " + std::to_string(starts.size()) + " starts");
  }
  std::set<std::string> named;
  for (const std::string& id : request.robots()) {
    if (!named.insert(id).second) {
      return Status::InvalidArgument("robot '" + id + "' is named twice in robots");
    }
    SEEKD_ASSIGN_OR_RETURN(const RobotPlanning robot, executor_.robots().PlanningOf(id));
    paces.push_back(robot.pace.Over(plan_request));
    if (!from_poses) continue;
    if (!robot.pose) {
      return Status::FailedPrecondition("robot '" + id +
                                        "' has not said where it is; give starts, one per robot");
    }
    starts.emplace_back(robot.pose->x, robot.pose->y);
  }
  return Status::Ok();
}

}  // namespace seekd::server

namespace seekd::server {

grpc::Status SearchServiceImpl::StartSearch(grpc::ServerContext* context,
                                            const v1::StartSearchRequest* request,
                                            v1::Search* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto start, FromProto(*request));
  start.started_by = tokens_.CallerOf(*context).name;
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto search, executor_.Start(start));
  ToProto(search, response);
  return grpc::Status::OK;
}

grpc::Status SearchServiceImpl::GetSearch(grpc::ServerContext*, const v1::GetSearchRequest* request,
                                          v1::Search* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto search, storage::SearchRepository(db_).Get(request->id()));
  ToProto(search, response);
  return grpc::Status::OK;
}

grpc::Status SearchServiceImpl::ListSearches(grpc::ServerContext*,
                                             const v1::ListSearchesRequest* request,
                                             v1::ListSearchesResponse* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto page,
                              PageFromProto(request->page_size(), request->page_token()));
  std::optional<storage::SearchState> state;
  if (request->state() != v1::SEARCH_STATE_UNSPECIFIED) {
    state = storage::ParseSearchState(v1::SearchState_Name(request->state()));
    if (!state) return ToGrpc(Status::InvalidArgument("state is not a search state"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto searches, storage::SearchRepository(db_).List(state, page));
  for (const auto& s : searches.items) ToProto(s, response->add_searches());
  response->set_next_page_token(MakePageToken(searches.next_after_row));
  return grpc::Status::OK;
}

grpc::Status SearchServiceImpl::CancelSearch(grpc::ServerContext* context,
                                             const v1::CancelSearchRequest* request,
                                             v1::Search* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto search, executor_.Cancel(request->id()));
  const std::string caller = tokens_.CallerOf(*context).name;
  if (!storage::IsFinal(search.state)) {
    if (Status s = storage::SearchRepository(db_).SetCancelledBy(search.id, caller); !s.ok())
      return ToGrpc(s);
    SPDLOG_INFO("search {}: cancel asked by {}", search.id, caller);
    if (search.cancelled_by.empty()) search.cancelled_by = caller;
  }
  ToProto(search, response);
  return grpc::Status::OK;
}

grpc::Status SearchServiceImpl::GetDetectionImage(grpc::ServerContext*,
                                                  const v1::GetDetectionImageRequest* request,
                                                  v1::DetectionImage* response) {
  if (request->search_id().empty() || request->sequence() <= 0) {
    return ToGrpc(Status::InvalidArgument(
        "GetDetectionImage needs search_id and the event's sequence (1 or more)"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto search,
                              storage::SearchRepository(db_).Get(request->search_id()));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto events, log_.After(search.id, request->sequence() - 1, 1));
  const std::string where = "event " + std::to_string(request->sequence()) + " of " + search.id;
  if (events.empty() || events.front().sequence() != request->sequence()) {
    return ToGrpc(Status::NotFound("no " + where));
  }
  std::string photo_id;
  for (const auto& d : events.front().detections()) {
    if (d.photo_id().empty()) continue;
    if (request->object().empty() || d.object() == request->object()) {
      photo_id = d.photo_id();
      break;
    }
  }
  if (photo_id.empty()) {
    return ToGrpc(
        Status::NotFound(where + " has no photo" +
                         (request->object().empty() ? "" : " of " + Quoted(request->object())) +
                         " (photos are kept for accepted detections by the image-based detector)"));
  }
  auto photo = storage::ImageRepository(db_).GetPhoto(photo_id);
  if (photo.status().code() == StatusCode::kNotFound) {
    return ToGrpc(Status::NotFound(where + "'s photo " + photo_id +
                                   " is no longer kept (photos are deleted after "
                                   "photo_retention_days, 30 by default)"));
  }
  if (!photo.ok()) return ToGrpc(photo.status());
  response->set_photo_id(photo->id);
  response->set_object(photo->object);
  response->set_media_type("image/jpeg");
  response->set_data(std::move(photo->jpeg));
  return grpc::Status::OK;
}

}  // namespace seekd::server
