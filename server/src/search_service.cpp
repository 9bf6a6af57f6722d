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
  auto plan_request = FromProto(*request);
  if (!plan_request.ok()) return ToGrpc(plan_request.status());
  plan_request->now_s = executor_.calendar().NowS();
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

namespace seekd::server {

grpc::Status SearchServiceImpl::StartSearch(grpc::ServerContext* context,
                                            const v1::StartSearchRequest* request,
                                            v1::Search* response) {
  auto start = FromProto(*request);
  if (!start.ok()) return ToGrpc(start.status());
  start->started_by = tokens_.CallerOf(*context).name;
  auto search = executor_.Start(*start);
  if (!search.ok()) return ToGrpc(search.status());
  ToProto(*search, response);
  return grpc::Status::OK;
}

grpc::Status SearchServiceImpl::GetSearch(grpc::ServerContext*, const v1::GetSearchRequest* request,
                                          v1::Search* response) {
  auto search = storage::SearchRepository(db_).Get(request->id());
  if (!search.ok()) return ToGrpc(search.status());
  ToProto(*search, response);
  return grpc::Status::OK;
}

grpc::Status SearchServiceImpl::ListSearches(grpc::ServerContext*,
                                             const v1::ListSearchesRequest* request,
                                             v1::ListSearchesResponse* response) {
  auto page = PageFromProto(request->page_size(), request->page_token());
  if (!page.ok()) return ToGrpc(page.status());
  std::optional<storage::SearchState> state;
  if (request->state() != v1::SEARCH_STATE_UNSPECIFIED) {
    state = storage::ParseSearchState(v1::SearchState_Name(request->state()));
    if (!state) return ToGrpc(Status::InvalidArgument("state is not a search state"));
  }
  auto searches = storage::SearchRepository(db_).List(state, *page);
  if (!searches.ok()) return ToGrpc(searches.status());
  for (const auto& s : searches->items) ToProto(s, response->add_searches());
  response->set_next_page_token(MakePageToken(searches->next_after_row));
  return grpc::Status::OK;
}

grpc::Status SearchServiceImpl::CancelSearch(grpc::ServerContext* context,
                                             const v1::CancelSearchRequest* request,
                                             v1::Search* response) {
  auto search = executor_.Cancel(request->id());
  if (!search.ok()) return ToGrpc(search.status());
  const std::string caller = tokens_.CallerOf(*context).name;
  if (!storage::IsFinal(search->state)) {
    if (Status s = storage::SearchRepository(db_).SetCancelledBy(search->id, caller); !s.ok())
      return ToGrpc(s);
    spdlog::info("search {}: cancel asked by {}", search->id, caller);
    if (search->cancelled_by.empty()) search->cancelled_by = caller;
  }
  ToProto(*search, response);
  return grpc::Status::OK;
}

grpc::Status SearchServiceImpl::GetDetectionImage(grpc::ServerContext*,
                                                  const v1::GetDetectionImageRequest* request,
                                                  v1::DetectionImage* response) {
  if (request->search_id().empty() || request->sequence() <= 0) {
    return ToGrpc(Status::InvalidArgument(
        "GetDetectionImage needs search_id and the event's sequence (1 or more)"));
  }
  auto search = storage::SearchRepository(db_).Get(request->search_id());
  if (!search.ok()) return ToGrpc(search.status());
  auto events = log_.After(search->id, request->sequence() - 1, 1);
  if (!events.ok()) return ToGrpc(events.status());
  const std::string where = "event " + std::to_string(request->sequence()) + " of " + search->id;
  if (events->empty() || events->front().sequence() != request->sequence()) {
    return ToGrpc(Status::NotFound("no " + where));
  }
  std::string photo_id;
  for (const auto& d : events->front().detections()) {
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
