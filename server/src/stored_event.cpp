#include "stored_event.hpp"

#include <google/protobuf/util/time_util.h>

#include <array>
#include <utility>

namespace seekd::server {
namespace {

using Kind = v1::SearchEvent::Kind;

constexpr std::array<std::pair<Kind, EventKind>, 13> kKinds = {{
    {v1::SearchEvent::STATE_CHANGED, EventKind::kStateChanged},
    {v1::SearchEvent::PLAN_MADE, EventKind::kPlanMade},
    {v1::SearchEvent::NAVIGATING, EventKind::kNavigating},
    {v1::SearchEvent::ARRIVED, EventKind::kArrived},
    {v1::SearchEvent::VIEWPOINT_SKIPPED, EventKind::kViewpointSkipped},
    {v1::SearchEvent::LOOKED, EventKind::kLooked},
    {v1::SearchEvent::DETECTION, EventKind::kDetection},
    {v1::SearchEvent::LOCATION_DONE, EventKind::kLocationDone},
    {v1::SearchEvent::REPLANNED, EventKind::kReplanned},
    {v1::SearchEvent::FINISHED, EventKind::kFinished},
    {v1::SearchEvent::NOTE, EventKind::kNote},
    {v1::SearchEvent::RECOVERY, EventKind::kRecovery},
    {v1::SearchEvent::POSE, EventKind::kPose},
}};

EventKind KindOf(Kind kind) { return SecondOf(kKinds, kind).value_or(EventKind::kUnknown); }

Kind ApiKind(EventKind kind) {
  return FirstOf(kKinds, kind).value_or(v1::SearchEvent::KIND_UNSPECIFIED);
}

constexpr std::array<std::pair<v1::SearchState, SearchState>, 9> kStates = {{
    {v1::PENDING, SearchState::kPending},
    {v1::PLANNING, SearchState::kPlanning},
    {v1::RUNNING, SearchState::kRunning},
    {v1::SUCCEEDED, SearchState::kSucceeded},
    {v1::EXHAUSTED, SearchState::kExhausted},
    {v1::CANCELLED, SearchState::kCancelled},
    {v1::FAILED, SearchState::kFailed},
    {v1::INTERRUPTED, SearchState::kInterrupted},
    {v1::INCOMPLETE, SearchState::kIncomplete},
}};

std::optional<SearchState> StoredState(v1::SearchState state) { return SecondOf(kStates, state); }

v1::SearchState ApiState(SearchState state) {
  return FirstOf(kStates, state).value_or(v1::SEARCH_STATE_UNSPECIFIED);
}

EventDetection ToPayload(const v1::Detection& d) {
  EventDetection out;
  out.object = d.object();
  out.confidence = d.confidence();
  if (d.has_position()) out.position = Eigen::Vector2d(d.position().x(), d.position().y());
  out.accepted = d.accepted();
  out.photo_id = d.photo_id();
  out.reason = d.reason();
  out.category = d.category();
  out.level = d.level();
  if (d.has_box()) {
    out.box = EventBox{d.box().x(), d.box().y(), d.box().width(), d.box().height()};
  }
  return out;
}

void FromPayload(const EventDetection& d, v1::Detection* out) {
  out->set_object(d.object);
  out->set_confidence(d.confidence);
  if (d.position) {
    out->mutable_position()->set_x(d.position->x());
    out->mutable_position()->set_y(d.position->y());
  }
  out->set_accepted(d.accepted);
  out->set_photo_id(d.photo_id);
  out->set_reason(d.reason);
  out->set_category(d.category);
  out->set_level(d.level);
  if (d.box) {
    auto* box = out->mutable_box();
    box->set_x(d.box->x);
    box->set_y(d.box->y);
    box->set_width(d.box->width);
    box->set_height(d.box->height);
  }
}

// Where the robot is, what it is at and what it saw.
void WhereFromPayload(const SearchEvent& p, v1::SearchEvent& e) {
  e.set_elapsed_s(p.elapsed_s);
  if (p.robot_pose) {
    e.mutable_robot_pose()->set_x(p.robot_pose->x);
    e.mutable_robot_pose()->set_y(p.robot_pose->y);
    e.mutable_robot_pose()->set_yaw(p.robot_pose->yaw);
  }
  e.set_location_id(p.location_id);
  e.set_location_name(p.location_name);
  for (const auto& d : p.detections) FromPayload(d, e.add_detections());
}

// The search's progress and outcome.
void ProgressFromPayload(const SearchEvent& p, v1::SearchEvent& e) {
  e.set_message(p.message);
  if (p.state) e.set_state(ApiState(*p.state));
  e.set_locations_done(p.locations_done);
  e.set_locations_total(p.locations_total);
  for (const auto& f : p.found) e.add_found(f);
  for (const auto& o : p.order) e.add_order(o);
  for (const auto& u : p.unsearched) {
    auto* out = e.add_unsearched();
    out->set_location_id(u.location_id);
    out->set_location_name(u.location_name);
    out->set_reason(u.reason);
    out->set_attempts(u.attempts);
  }
  e.set_recovery_s(p.recovery_s);
  e.set_robot(p.robot);
}

}  // namespace

std::string_view KindWord(Kind kind) {
  const EventKind own = KindOf(kind);
  return own == EventKind::kUnknown ? "KIND_UNSPECIFIED" : ToString(own);
}

SearchEvent ToPayload(const v1::SearchEvent& e) {
  SearchEvent p;
  p.kind = KindOf(e.kind());
  p.elapsed_s = e.elapsed_s();
  if (e.has_robot_pose())
    p.robot_pose = Pose2D{e.robot_pose().x(), e.robot_pose().y(), e.robot_pose().yaw()};
  p.location_id = e.location_id();
  p.location_name = e.location_name();
  for (const auto& d : e.detections()) p.detections.push_back(ToPayload(d));
  p.message = e.message();
  p.state = StoredState(e.state());
  p.locations_done = e.locations_done();
  p.locations_total = e.locations_total();
  p.found.assign(e.found().begin(), e.found().end());
  p.order.assign(e.order().begin(), e.order().end());
  if (e.has_time()) p.time = google::protobuf::util::TimeUtil::ToString(e.time());
  for (const auto& u : e.unsearched()) {
    p.unsearched.push_back({u.location_id(), u.location_name(), u.reason(), u.attempts()});
  }
  p.recovery_s = e.recovery_s();
  p.robot = e.robot();
  return p;
}

v1::SearchEvent ToApi(const SearchEvent& p) {
  v1::SearchEvent e;
  e.set_kind(ApiKind(p.kind));
  WhereFromPayload(p, e);
  ProgressFromPayload(p, e);
  if (!p.time.empty()) google::protobuf::util::TimeUtil::FromString(p.time, e.mutable_time());
  return e;
}

Result<v1::SearchEvent> FromPayload(const SearchEvent& p) {
  if (ApiKind(p.kind) == v1::SearchEvent::KIND_UNSPECIFIED) {
    return Status(StatusCode::kDataLoss, "a stored event names no kind");
  }
  google::protobuf::Timestamp time;
  if (!p.time.empty() && !google::protobuf::util::TimeUtil::FromString(p.time, &time)) {
    return Status(StatusCode::kDataLoss, "a stored event has the time " + Quoted(p.time));
  }
  return ToApi(p);
}

}  // namespace seekd::server
