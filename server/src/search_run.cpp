#include "search_run.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "on_the_map.hpp"
#include "seekd/maps/polygon.hpp"
#include "seekd/storage/image_repository.hpp"

namespace seekd::server {
namespace {

std::string Coordinates(const Pose2D& p) {
  return "(" + std::to_string(p.x).substr(0, 5) + ", " + std::to_string(p.y).substr(0, 5) + ")";
}

// What the detector said; the search adds whether it counts.
EventDetection ToEvent(const hw::Detection& d) {
  EventDetection out;
  out.object = d.object;
  out.confidence = d.confidence;
  out.position = d.position;
  out.category = d.category;
  if (d.box) out.box = EventBox{d.box->x, d.box->y, d.box->width, d.box->height};
  return out;
}

}  // namespace

SearchRun::SearchRun(RunContext ctx, std::string id, StartRequest request, ActiveRobot robot,
                     std::stop_token stop, const std::atomic<bool>& interrupted)
    : ctx_(ctx),
      id_(std::move(id)),
      request_(std::move(request)),
      robot_(std::move(robot)),
      interrupted_(interrupted),
      forward_(stop, [this] { halt_.request_stop(); }),
      stop_robot_(halt_.get_token(),
                  [this] {
                    spdlog::info("search {}: stop requested; telling robot {} to stop", id_,
                                 robot_.id);
                    if (Status s = robot_.robot->Stop(); !s.ok()) {
                      spdlog::error("search {}: robot {} did not take the stop: {}", id_, robot_.id,
                                    s.message());
                    }
                  }),
      rng_(request_.plan.seed * 2654435761u + 17) {}

hw::Deadline SearchRun::DeadlineFor(double expected_robot_s) const {
  return std::chrono::steady_clock::now() +
         std::chrono::milliseconds(static_cast<long>(
             (robot_.call_timeout_s + robot_.wall_per_robot_s * expected_robot_s) * 1000));
}

SearchEvent SearchRun::Event(EventKind kind) const {
  SearchEvent e;
  e.kind = kind;
  e.elapsed_s = robot_.clock->NowS() - t0_;
  e.robot_pose = pose_;
  e.locations_done = done_;
  e.locations_total = total_;
  e.found.assign(found_.begin(), found_.end());
  return e;
}

SearchEvent SearchRun::LocationEvent(EventKind kind,
                                     const storage::LocationRecord& location) const {
  SearchEvent e = Event(kind);
  e.location_id = location.id;
  e.location_name = location.spec.name;
  return e;
}

// No motion that is not recorded: the first event that cannot be stored halts the search.
void SearchRun::Stored(const Status& status, std::string_view what) {
  if (status.ok() || !storage_failure_.ok()) return;
  spdlog::error("search {}: cannot store {}; stopping the search: {}", id_, what, status.message());
  storage_failure_ = status;
  // Only a full disk clears by itself; anything else is a fault to report as what it is.
  const bool full = status.code() == StatusCode::kResourceExhausted;
  ctx_.events.Halt(full ? Status::Unavailable("search " + id_ +
                                                " stopped: its events cannot be stored (" +
                                                status.message() +
                                                "); its final state is stored once there is space")
                          : Status::Internal("search " + id_ + " stopped: " + std::string(what) +
                                             " could not be stored (" + status.message() +
                                             "); the server log has the details"));
  halt_.request_stop();
}

// Told events are posted; Recorded stores them before the robot moves.
void SearchRun::Emit(SearchEvent event) { ctx_.events.Post(std::move(event)); }

Status SearchRun::Recorded() {
  const Status flushed = ctx_.events.Flush();
  Stored(flushed, "an event");
  return flushed;
}

SearchEvent SearchRun::StateEvent(EventKind kind, SearchState state,
                                  const std::string& message) const {
  SearchEvent e = Event(kind);
  e.state = state;
  e.message = message;
  return e;
}

void SearchRun::SetState(SearchState state, const std::string& message) {
  SearchEvent e = StateEvent(EventKind::kStateChanged, state, message);
  Stored(ctx_.events.Record(std::move(e), {state, {found_.begin(), found_.end()}, message, {}}),
         "a state change");
}

// The final state is retried until it is stored; at a shutdown the next start writes it
// (INTERRUPTED, from the stored events).
bool SearchRun::StoreFinal(SearchState state, const std::string& message) {
  const std::vector<std::string> found(found_.begin(), found_.end());
  SearchEvent finished = StateEvent(EventKind::kFinished, state, message);
  finished.recovery_s = recovery_s_;
  for (const auto& [lid, u] : unreached_) {
    finished.unsearched.push_back({lid, u.name, u.reason, u.attempts});
  }
  for (const auto& [lid, o] : omitted_) {
    finished.unsearched.push_back({lid, o.first, "left out of the plan: " + o.second, 0});
  }
  for (int attempt = 0;; ++attempt) {
    const Status stored = ctx_.events.Record(finished, {state, found, message, Outcomes()});
    if (stored.ok()) break;
    if (attempt == 0) {
      spdlog::error("search {}: cannot store its final state {}; retrying: {}", id_,
                    ToString(state), stored.message());
    }
    if (interrupted_) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  ctx_.events.ClearHalt();
  return true;
}

// What the search found, or did not, of each target, for the memory of objects: nothing for a
// target that it neither found nor looked for anywhere.
Memory SearchRun::Outcomes() const {
  Memory memory;
  if (plan_.map.id.empty()) return memory;  // it never planned
  for (const auto& target : request_.plan.targets) {
    SearchOutcome o;
    o.search_id = id_;
    o.object = target;
    o.map_id = plan_.map.id;
    o.ended_at_s = ctx_.calendar.NowS();
    if (auto it = found_at_.find(target); it != found_at_.end()) {
      o.found_at = it->second.location;
      o.searched = it->second.missed;
    } else {
      o.searched = searched_;
    }
    if (o.found_at || !o.searched.empty()) memory.outcomes.push_back(std::move(o));
  }
  return memory;
}

void SearchRun::Finish(SearchState state, std::string message) {
  // Free the robot before announcing the end: a client that starts the next search as soon as
  // it sees FINISHED must find the robot idle. This thread does not touch it again.
  ctx_.robots.Release(robot_.id);
  if (!storage_failure_.ok()) {
    state = SearchState::kFailed;
    message = "stopped: events could not be stored (" + storage_failure_.message() + ")";
  }
  if (StoreFinal(state, message)) {
    spdlog::info("search {}: {} ({}), found {} of {}", id_, ToString(state), message,
                 found_.size(), request_.plan.targets.size());
  } else {
    spdlog::warn(
        "search {}: final state {} not stored before the shutdown; the next start records it "
        "as INTERRUPTED",
        id_, ToString(state));
  }
}

// SUCCEEDED when every target is found; otherwise EXHAUSTED only when every location that
// could hold a target was searched, INCOMPLETE (naming the others) when some were not.
void SearchRun::FinishWithOutcome() {
  const size_t targets = request_.plan.targets.size();
  if (found_.size() == targets) {
    Finish(SearchState::kSucceeded, "found every target");
  } else if (unreached_.empty() && omitted_.empty()) {
    Finish(SearchState::kExhausted, "searched every location; found " +
                                                 std::to_string(found_.size()) + " of " +
                                                 std::to_string(targets));
  } else {
    Finish(SearchState::kIncomplete,
           (stuck_.empty() ? "" : stuck_ + "; ") + "found " + std::to_string(found_.size()) +
               " of " + std::to_string(targets) + "; " + UnsearchedSummary());
  }
}

std::string SearchRun::UnsearchedSummary() const {
  const size_t n = unreached_.size() + omitted_.size();
  std::string out = std::to_string(n) + (n == 1 ? " location" : " locations") + " not searched: ";
  bool first = true;
  auto add = [&](const std::string& name, const std::string& why) {
    out += (first ? "" : ", ") + name + " (" + why + ")";
    first = false;
  };
  for (const auto& [lid, u] : unreached_) add(u.name, u.reason);
  for (const auto& [lid, o] : omitted_) add(o.first, o.second);
  return out;
}

SearchState SearchRun::StoppedState() const {
  return interrupted_ ? SearchState::kInterrupted : SearchState::kCancelled;
}

// A pose off the map (a driver that is not localised on this map, or garbage) is not
// believed: the last good one stays, and the search says so once.
void SearchRun::RefreshPose() {
  auto p = robot_.robot->GetPose(DeadlineFor(0));
  if (!p.ok()) return;
  if (plan_.costmap) {
    if (Status on = CheckOnTheMap(*p, plan_.costmap->info()); !on.ok()) {
      if (!off_map_reported_) {
        off_map_reported_ = true;
        SearchEvent e = Event(EventKind::kNote);
        e.message = on.message();
        Emit(std::move(e));
        spdlog::warn("search {}: robot {}: {}", id_, robot_.id, on.message());
      }
      return;
    }
  }
  pose_ = *p;
}

void SearchRun::OrderEvent(EventKind kind) {
  SearchEvent e = Event(kind);
  for (const auto& s : plan_.plan.steps) e.order.push_back(plan_.locations[s.location].spec.name);
  for (const auto& o : plan_.plan.omitted) {
    const std::string& name = plan_.locations[o.location].spec.name;
    if (!e.message.empty()) e.message += "; ";
    e.message += "left out " + name + ": " + std::string(planner::ToString(o.reason));
  }
  Emit(std::move(e));
}

// A location no target can be at is rightly left out of the plan; one the robot cannot get to
// is not searched, and the outcome says so.
void SearchRun::UpdateOmitted() {
  omitted_.clear();
  for (const auto& o : plan_.plan.omitted) {
    const storage::LocationRecord& location = plan_.locations[o.location];
    if (o.reason != planner::OmitReason::kAllImpossible && !unreached_.count(location.id)) {
      omitted_[location.id] = {location.spec.name, std::string(planner::ToString(o.reason))};
    }
  }
}

void SearchRun::Execute() {
  t0_ = robot_.clock->NowS();
  bayes_ = request_.plan.cost == planner::CostFunction::kExpectedTime;
  SetState(SearchState::kPlanning, "");
  if (!MakeFirstPlan()) return;
  OrderEvent(EventKind::kPlanMade);
  SetState(SearchState::kRunning, "");
  while (true) {
    if (plan_.plan.steps.empty()) {
      bool ended = false;
      if (!RetryUnreached(ended)) break;
      if (ended) return;
      continue;
    }
    if (halt_.stop_requested()) {
      Finish(StoppedState(),
             "stopped before " + plan_.locations[plan_.plan.steps[0].location].spec.name);
      return;
    }
    const Next next = VisitNext();
    if (next == Next::kEnded) return;
    if (next == Next::kDone) break;
  }
  FinishWithOutcome();
}

bool SearchRun::MakeFirstPlan() {
  if (request_.has_start) {
    Status placed = Recorded();
    if (placed.ok()) {
      placed = robot_.robot->PlaceAt(
          {request_.plan.start.x(), request_.plan.start.y(), request_.start_yaw}, DeadlineFor(0));
    }
    if (!placed.ok()) {
      spdlog::info("search {}: robot {} not placed at the start ({}); planning from its pose", id_,
                   robot_.id, placed.message());
    }
  }
  RefreshPose();
  request_.plan.start = pose_.xy();
  request_.plan.strategy = request_.strategy;
  request_.plan.strategy_options = request_.strategy_options;
  request_.plan.now_s = ctx_.calendar.NowS();  // the memory of searches as of now
  auto world = LoadWorld(ctx_.db, ctx_.costmaps, request_.plan);  // validated at the start
  if (!world.ok()) {
    Finish(SearchState::kFailed, world.status().message());
    return false;
  }
  world_ = std::move(world).value();
  auto plan = PlanOn(*world_, ctx_.costmaps, request_.plan, progress_);
  if (!plan.ok()) {
    Finish(SearchState::kFailed, plan.status().message());
    return false;
  }
  plan_ = std::move(plan).value();
  progress_.belief = plan_.probabilities;
  total_ = static_cast<int>(plan_.plan.steps.size());
  UpdateOmitted();
  return true;
}

// Goes to the plan's first location and searches it, then replans the rest.
SearchRun::Next SearchRun::VisitNext() {
  const planner::PlanStep step = plan_.plan.steps.front();
  const storage::LocationRecord location = plan_.locations[step.location];
  progress_.exclude_location_ids.insert(location.id);
  const Eigen::Vector2d centre = maps::Centroid(location.spec.polygon);
  Pose2D goal{step.viewpoint.x(), step.viewpoint.y(),
                  std::atan2(centre.y() - step.viewpoint.y(), centre.x() - step.viewpoint.x())};
  const Status reached = Navigate(location, goal, step.distance_m, plan_.candidates[step.location]);
  if (halt_.stop_requested()) {
    Finish(StoppedState(), "stopped on the way to " + location.spec.name);
    return Next::kEnded;
  }
  reached_ = reached.ok();
  weak_.clear();
  std::string ended;
  Next next = Next::kGoOn;
  bool partly = false;
  if (reached_) {
    Emit(LocationEvent(EventKind::kArrived, location));
    ended = SearchAt(location, next, partly);
    if (next == Next::kEnded) return next;
  }
  // A location searched through is done; one reached but searched only in part keeps its
  // count of attempts, so that its retries end.
  if (reached_ && !partly) {
    unreached_.erase(location.id);
    searched_.push_back(location.spec.name);
  }
  if (!reached_ || partly) {
    Unreached& u = unreached_[location.id];
    u.name = location.spec.name;
    u.reason =
        reached_ ? "searched in part: " + ended : "viewpoint not reached: " + reached.ToString();
    u.attempts += 1;
    u.viewpoints.push_back(step.viewpoint);
    if ((goal.xy() - step.viewpoint).norm() > 1e-9) u.viewpoints.push_back(goal.xy());
    if (!reached_) ended = "viewpoint not reached";
  }
  ++done_;
  SearchEvent location_done = LocationEvent(EventKind::kLocationDone, location);
  location_done.message = ended;
  Emit(std::move(location_done));
  if (request_.stop_when_found && found_.size() == request_.plan.targets.size()) {
    return Next::kDone;
  }
  if (!stuck_.empty()) {
    // The search ends here; what the plan still held is named in its outcome.
    for (const auto& s : plan_.plan.steps) {
      const storage::LocationRecord& l = plan_.locations[s.location];
      if (!unreached_.count(l.id))
        unreached_[l.id] = {l.spec.name, "not tried: the robot was stuck", 0, {}};
    }
    return Next::kDone;
  }
  if (bayes_ && reached_ && !partly && progress_.belief.count(location.id)) UpdateBelief(location);
  last_viewpoint_ = reached_ ? goal.xy() : step.viewpoint;
  return Replan(*last_viewpoint_) ? Next::kGoOn : Next::kEnded;
}

// Navigates to the viewpoint; when that fails, tries the recoveries before giving up on it.
Status SearchRun::Navigate(const storage::LocationRecord& location, Pose2D& goal,
                           double distance_m, const std::vector<Eigen::Vector2d>& alternatives) {
  SearchEvent nav = LocationEvent(EventKind::kNavigating, location);
  nav.message = "to " + Coordinates(goal);
  Emit(std::move(nav));
  Status reached = DriveTo(location, goal, DeadlineFor(distance_m / 0.05));
  RefreshPose();
  // UNAVAILABLE: the driver is not there; CANCELLED without a stop of ours: it went away (or
  // restarted) during the motion.
  if ((reached.code() == StatusCode::kUnavailable || reached.code() == StatusCode::kCancelled) &&
      !halt_.stop_requested()) {
    reached = AwaitDriver(location, goal, reached);
  }
  if (!reached.ok() && reached.code() != StatusCode::kUnavailable && !halt_.stop_requested() &&
      request_.recovery.enabled) {
    reached = Recover(location, goal, alternatives, reached);
  }
  if (reached.ok()) {
    failed_in_a_row_ = 0;
    return reached;
  }
  if (halt_.stop_requested()) return reached;
  SearchEvent skipped = LocationEvent(EventKind::kViewpointSkipped, location);
  skipped.message = reached.ToString();
  Emit(std::move(skipped));
  spdlog::warn("search {}: viewpoint of {} skipped: {}", id_, location.spec.name,
               reached.ToString());
  if (++failed_in_a_row_ >= request_.recovery.stuck_after) {
    stuck_ = "the robot is stuck: " + std::to_string(failed_in_a_row_) +
             " navigations failed in a row, the last: " + reached.ToString();
    spdlog::warn("search {}: {}", id_, stuck_);
  }
  return reached;
}

// A robot whose driver went away cannot recover by moving: wait for the driver to come back
// (at most reconnect_wait_s) and try the goal again once.
Status SearchRun::AwaitDriver(const storage::LocationRecord& location, const Pose2D& goal,
                              const Status& failure) {
  if (!robot_.await_driver) return failure;
  SearchEvent e = LocationEvent(EventKind::kRecovery, location);
  e.message = "waiting up to " + std::to_string(std::lround(robot_.reconnect_wait_s)) +
              " s for the robot's driver after: " + failure.ToString();
  Emit(std::move(e));
  spdlog::warn("search {}: robot {} lost its driver; waiting for it: {}", id_, robot_.id,
               failure.message());
  if (Status back = robot_.await_driver(halt_.get_token()); !back.ok()) return failure;
  spdlog::info("search {}: robot {}'s driver is back", id_, robot_.id);
  Status reached = DriveTo(location, goal, NavigationDeadline(goal));
  RefreshPose();
  return reached;
}

// The recoveries of a navigation stack (move_base, Nav2), cheapest first, each announced: wait
// for localisation, turn in place, back up, and then another of the location's viewpoints;
// after each the goal is tried again. `goal` becomes the viewpoint that was reached.
Status SearchRun::Recover(const storage::LocationRecord& location, Pose2D& goal,
                          const std::vector<Eigen::Vector2d>& alternatives, const Status& failure) {
  struct Recovery {
    const char* name;
    std::function<Status()> act;
  };
  OnTheMap robot(*robot_.robot, plan_.costmap->info(), [this] { return Recorded(); });
  std::vector<Recovery> recoveries = {
      {"re-localising", [&] { return robot_.robot->GetPose(DeadlineFor(0)).status(); }},
      {"turning in place", [&] { return robot.Rotate(2 * M_PI, DeadlineFor(10)); }},
      {"backing up", [&] { return robot.DriveStraight(-0.3, DeadlineFor(2)); }},
  };
  const std::optional<Pose2D> other = OtherViewpoint(location, goal, alternatives);
  if (other) {
    recoveries.push_back({"trying another viewpoint", [&] {
                            goal = *other;
                            return Status::Ok();
                          }});
  }
  Status last = failure;
  for (const Recovery& r : recoveries) {
    if (halt_.stop_requested()) break;
    SearchEvent e = LocationEvent(EventKind::kRecovery, location);
    e.message = std::string(r.name) + " after: " + last.ToString();
    Emit(std::move(e));
    spdlog::info("search {}: recovery for {}: {} ({})", id_, location.spec.name, r.name,
                 last.ToString());
    const double t = robot_.clock->NowS();
    const Status acted = r.act();
    recovery_s_ += robot_.clock->NowS() - t;
    if (acted.code() == StatusCode::kCancelled) return acted;
    RefreshPose();
    if (halt_.stop_requested()) break;
    const double t_nav = robot_.clock->NowS();
    last = DriveTo(location, goal, NavigationDeadline(goal));
    RefreshPose();
    if (last.ok()) break;
    recovery_s_ += robot_.clock->NowS() - t_nav;  // a navigation that failed again is lost time
  }
  return last;
}

// The reporter reads the run's counters while this thread waits for NavigateTo, which changes
// none of them; it is idle again when NavigateTo's result is used.
Status SearchRun::DriveTo(const storage::LocationRecord& location, const Pose2D& goal,
                          hw::Deadline deadline) {
  SEEKD_RETURN_IF_ERROR(Recorded());
  if (robot_.pose_update_s <= 0) return robot_.robot->NavigateTo(goal, deadline, halt_.get_token());
  if (!reporter_thread_.joinable()) {
    reporter_thread_ = std::jthread([this](std::stop_token stop) { ReportPoses(stop); });
  }
  SetReporting(&location);
  Status status = robot_.robot->NavigateTo(goal, deadline, halt_.get_token());
  SetReporting(nullptr);
  return status;
}

// Starts the reports of a drive to `location`, or (null) ends them, waiting for one being told.
void SearchRun::SetReporting(const storage::LocationRecord* location) {
  std::unique_lock lock(reporter_.mutex);
  reporter_.location = location;
  if (location != nullptr) ++reporter_.drive;
  reporter_.changed.notify_all();
  if (location == nullptr) reporter_.changed.wait(lock, [&] { return !reporter_.busy; });
}

// A POSE event every pose_update_s of wall time while the robot drives, when it has moved
// 2 cm or more since the last pose told, so that a map can show it moving.
void SearchRun::ReportPoses(std::stop_token stop) {
  const auto interval = std::chrono::milliseconds(std::lround(robot_.pose_update_s * 1000));
  std::unique_lock lock(reporter_.mutex);
  std::uint64_t drive = 0;
  Pose2D told;
  for (;;) {
    if (!reporter_.changed.wait(lock, stop, [&] { return reporter_.location != nullptr; })) return;
    if (reporter_.drive != drive) {
      drive = reporter_.drive;
      told = pose_;
    }
    const bool ended = reporter_.changed.wait_for(lock, stop, interval, [&] {
      return reporter_.location == nullptr || reporter_.drive != drive;
    });
    if (stop.stop_requested()) return;
    if (ended) continue;
    reporter_.busy = true;
    const storage::LocationRecord& location = *reporter_.location;
    lock.unlock();
    ReportPose(location, told, interval);
    lock.lock();
    reporter_.busy = false;
    reporter_.changed.notify_all();
  }
}

void SearchRun::ReportPose(const storage::LocationRecord& location, Pose2D& told,
                           std::chrono::milliseconds timeout) {
  const auto pose = robot_.robot->GetPose(std::chrono::steady_clock::now() + timeout);
  if (!pose.ok() || (pose->xy() - told.xy()).norm() < 0.02) return;
  told = *pose;
  SearchEvent e = LocationEvent(EventKind::kPose, location);
  e.robot_pose = told;
  Emit(std::move(e));
}

hw::Deadline SearchRun::NavigationDeadline(const Pose2D& goal) const {
  // Three times the straight line (paths in homes are rarely longer) at 0.05 m/s.
  return DeadlineFor(3 * (goal.xy() - pose_.xy()).norm() / 0.05);
}

// The candidate viewpoint of the location nearest the robot that is not within 0.5 m of
// `goal`, facing the location; nullopt when there is none.
std::optional<Pose2D> SearchRun::OtherViewpoint(
    const storage::LocationRecord& location, const Pose2D& goal,
    const std::vector<Eigen::Vector2d>& alternatives) const {
  const Eigen::Vector2d* best = nullptr;
  for (const auto& c : alternatives) {
    if ((c - goal.xy()).norm() < 0.5) continue;
    if (!best || (c - pose_.xy()).norm() < (*best - pose_.xy()).norm()) best = &c;
  }
  if (!best) return std::nullopt;
  const Eigen::Vector2d centre = maps::Centroid(location.spec.polygon);
  return Pose2D{best->x(), best->y(),
                    std::atan2(centre.y() - best->y(), centre.x() - best->x())};
}

std::string SearchRun::SearchAt(const storage::LocationRecord& location, Next& next, bool& partly) {
  OnTheMap robot(*robot_.robot, plan_.costmap->info(), [this] { return Recorded(); });
  search::StrategyContext ctx{
      location.spec.name,
      location.spec.polygon,
      request_.plan.targets,
      robot,
      *robot_.detector,
      *plan_.costmap,
      rng_,
      halt_.get_token(),
      [this](double expected_s) { return DeadlineFor(expected_s); },
      [&](const search::StrategyEvent& se) { HearStrategy(location, se); },
      [this] { return request_.stop_when_found && found_.size() == request_.plan.targets.size(); },
      [&](const Pose2D& goal, const Status& failure) {
        if (!request_.recovery.enabled) return failure;
        Pose2D to = goal;  // the start point: no other viewpoint stands in for it
        return Recover(location, to, {}, failure);
      }};
  const search::StrategyReport report =
      search::SearchLocation(request_.strategy, ctx, request_.strategy_options);
  RefreshPose();
  // Only our own stop ends the search; a step a driver cancelled (it went away) just failed.
  if (halt_.stop_requested()) {
    Finish(StoppedState(), "stopped while searching " + location.spec.name);
    next = Next::kEnded;
    return "";
  }
  if (!report.status.ok()) {
    spdlog::warn("search {}: searching {} failed: {}", id_, location.spec.name,
                 report.status.ToString());
    partly = true;  // not searched through: retried like a location not reached
    return "step failed: " + report.status.ToString();
  }
  partly = report.partly;
  return report.ended_because;
}

void SearchRun::HearStrategy(const storage::LocationRecord& location,
                             const search::StrategyEvent& se) {
  pose_ = se.pose;
  bool newly_found = false;
  Memory memory;
  SearchEvent e;
  switch (se.kind) {
    case search::StrategyEvent::Kind::kLooked:
      e = Event(se.detections.empty() ? EventKind::kLooked : EventKind::kDetection);
      newly_found = AddDetections(location, se, e, memory);
      break;
    case search::StrategyEvent::Kind::kPointSkipped:
      e = Event(EventKind::kViewpointSkipped);
      break;
    default:
      e = Event(EventKind::kNote);
      break;
  }
  e.location_id = location.id;
  e.location_name = location.spec.name;
  if (!se.message.empty()) e.message = se.message;
  if (!newly_found) {
    Emit(std::move(e));
    return;
  }
  // The search's found list (and the memory of the sighting) change with the event that says so,
  // and not at all when it cannot be stored.
  std::vector<std::string> newly;
  for (const auto& sighting : memory.sightings) newly.push_back(sighting.object);
  const Status stored = ctx_.events.Record(
      std::move(e), {SearchState::kRunning, {found_.begin(), found_.end()}, "", std::move(memory)});
  if (!stored.ok()) {
    for (const auto& object : newly) found_.erase(object), found_at_.erase(object);
  }
  Stored(stored, "a detection");
}

// The look's detections into the event; true when a target is found for the first time (its
// sighting goes into `memory`).
bool SearchRun::AddDetections(const storage::LocationRecord& location,
                              const search::StrategyEvent& se, SearchEvent& e,
                              Memory& memory) {
  bool newly_found = false;
  for (const auto& d : se.detections) {
    EventDetection& out = e.detections.emplace_back(ToEvent(d));
    const std::string outside = Outside(location, d.position);
    out.accepted = d.confidence >= request_.min_confidence && outside.empty();
    if (!outside.empty()) {
      out.reason = outside;
      spdlog::info("search {}: {} seen but not counted: {}", id_, d.object, outside);
    } else if (!out.accepted) {
      out.reason = fmt::format("confidence below {:.2f}", request_.min_confidence);
      weak_.insert(d.object);
    }
    if (out.accepted) KeepPhoto(d, out);
    if (!out.accepted || !found_.insert(d.object).second) continue;
    newly_found = true;
    found_at_[d.object] = {location.spec.name, searched_};
    memory.sightings.push_back({d.object, plan_.map.id, location.spec.name, d.position.x(),
                                d.position.y(), ctx_.calendar.NowS(), id_, d.confidence,
                                out.photo_id});
    spdlog::info("search {}: found {} at {} (confidence {:.2f}{}{})", id_, d.object,
                 location.spec.name, d.confidence, d.category.empty() ? "" : ", seen as ",
                 d.category);
  }
  e.found.assign(found_.begin(), found_.end());
  return newly_found;
}

// Why a detection placed at `p` does not lie on `location` (empty when it does, within the
// placement tolerance).
std::string SearchRun::Outside(const storage::LocationRecord& location,
                               const Eigen::Vector2d& p) const {
  const maps::Polygon& polygon = location.spec.polygon;
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return "placed nowhere (not a number)";
  if (polygon.size() < 3 || maps::ContainsEvenOdd(polygon, p)) return "";
  const double gap = maps::PointPolygonDistance(polygon, p);
  if (gap <= request_.placement_tolerance_m) return "";
  return fmt::format("placed at ({:.2f}, {:.2f}), {:.2f} m outside {}", p.x(), p.y(), gap,
                     location.spec.name);
}

// An accepted detection's photo is stored before the event that names it.
void SearchRun::KeepPhoto(const hw::Detection& d, EventDetection& out) {
  if (d.snapshot_jpeg.empty()) return;
  auto photo = storage::ImageRepository(ctx_.db).AddPhoto(id_, d.object, d.snapshot_jpeg,
                                                          ctx_.calendar.NowS());
  if (!photo.ok()) {
    spdlog::warn("search {}: the photo of {} is not kept: {}", id_, d.object,
                 photo.status().message());
    return;
  }
  out.photo_id = *photo;
  spdlog::info("search {}: photo {} of {} kept ({} bytes)", id_, *photo, d.object,
               d.snapshot_jpeg.size());
}

// Bayes' rule for each target not yet found: a miss lowers this location's probability, a weak
// detection raises it and allows one more search of the location.
void SearchRun::UpdateBelief(const storage::LocationRecord& location) {
  std::vector<planner::LookOutcome> outcomes;
  for (const auto& target : request_.plan.targets) {
    outcomes.push_back(found_.count(target)  ? planner::LookOutcome::kFound
                       : weak_.count(target) ? planner::LookOutcome::kWeakDetection
                                             : planner::LookOutcome::kMiss);
  }
  planner::UpdateAfterLook(progress_.belief, location.id, outcomes, request_.plan.detector);
  const bool search_again = std::count(outcomes.begin(), outcomes.end(),
                                       planner::LookOutcome::kWeakDetection) > 0;
  if (search_again && revisited_.insert(location.id).second) {
    progress_.exclude_location_ids.erase(location.id);
    spdlog::info("search {}: weak detection at {}; it may be searched again", id_,
                 location.spec.name);
  }
}

// Replans the rest from where the robot is, with the same cost function.
bool SearchRun::Replan(std::optional<Eigen::Vector2d> fallback_start) {
  request_.plan.start = pose_.xy();
  auto next = PlanOn(*world_, ctx_.costmaps, request_.plan, progress_);
  if (!next.ok() && fallback_start) {
    // The robot may stand where the costmap says it cannot (e.g. mis-localised): plan from the
    // last viewpoint instead.
    request_.plan.start = *fallback_start;
    next = PlanOn(*world_, ctx_.costmaps, request_.plan, progress_);
  }
  if (!next.ok()) {
    Finish(SearchState::kFailed, "replanning failed: " + next.status().message());
    return false;
  }
  plan_ = std::move(next).value();
  total_ = done_ + static_cast<int>(plan_.plan.steps.size());
  UpdateOmitted();
  if (!plan_.plan.steps.empty()) OrderEvent(EventKind::kReplanned);
  return true;
}

// Once the plan is done: the locations not reached get another attempt (after a back-off, from
// another viewpoint when one exists) while they have attempts left. False when there is
// nothing to retry; `ended` when the search ended meanwhile (stopped, or replanning failed).
bool SearchRun::RetryUnreached(bool& ended) {
  if (!stuck_.empty() ||
      (request_.stop_when_found && found_.size() == request_.plan.targets.size())) {
    return false;
  }
  std::vector<std::string> retry;
  for (const auto& [lid, u] : unreached_) {
    if (u.attempts < request_.recovery.location_attempts) retry.push_back(lid);
  }
  if (retry.empty()) return false;
  SearchEvent note = Event(EventKind::kRecovery);
  note.message = "retrying " + std::to_string(retry.size()) + " location(s) not reached, after " +
                 std::to_string(request_.recovery.retry_backoff_s).substr(0, 4) + " s";
  Emit(std::move(note));
  const double wait_s = request_.recovery.retry_backoff_s * robot_.wall_per_robot_s;
  std::condition_variable_any cv;
  std::mutex m;
  std::unique_lock lock(m);
  cv.wait_for(lock, halt_.get_token(), std::chrono::duration<double>(wait_s), [] { return false; });
  if (halt_.stop_requested()) {
    Finish(StoppedState(), "stopped before retrying the locations not reached");
    ended = true;
    return true;
  }
  for (const auto& lid : retry) {
    progress_.exclude_location_ids.erase(lid);
    progress_.avoid_viewpoints[lid] = unreached_[lid].viewpoints;
  }
  done_ -= static_cast<int>(retry.size());  // they count as done once searched
  ended = !Replan(last_viewpoint_);
  // A location the plan leaves out now (unreachable from here) stays unreached.
  for (const auto& lid : retry) {
    const bool planned =
        std::any_of(plan_.plan.steps.begin(), plan_.plan.steps.end(),
                    [&](const auto& s) { return plan_.locations[s.location].id == lid; });
    if (!planned) {
      unreached_[lid].attempts = request_.recovery.location_attempts;
      progress_.exclude_location_ids.insert(lid);
      ++done_;
    }
  }
  return true;
}

}  // namespace seekd::server
