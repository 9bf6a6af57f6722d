#include "seekd/server/executor.hpp"

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/time_util.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "seekd/storage/repositories.hpp"

namespace seekd::server {
namespace {

// storage::SearchState and v1::SearchState list the states in the same order; the proto's 0 is
// UNSPECIFIED.
v1::SearchState StateToProto(storage::SearchState s) {
  return static_cast<v1::SearchState>(static_cast<int>(s) + 1);
}

void SetPose(const hw::Pose2D& p, v1::Pose2D* out) {
  out->set_x(p.x);
  out->set_y(p.y);
  out->set_yaw(p.yaw);
}

}  // namespace

std::string EventLog::ToJson(const std::string& search_id, v1::SearchEvent& event) {
  event.set_search_id(search_id);
  event.clear_sequence();
  // Not TimeUtil::GetCurrentTime(): in protobuf 3.21 it has whole seconds only.
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  *event.mutable_time() = google::protobuf::util::TimeUtil::NanosecondsToTimestamp(
      std::chrono::duration_cast<std::chrono::nanoseconds>(now).count());
  std::string json;
  google::protobuf::util::MessageToJsonString(event, &json);
  return json;
}

void EventLog::Notify(const std::string& search_id, std::int64_t seq) {
  {
    std::scoped_lock lock(mutex_);
    last_[search_id] = seq;
  }
  changed_.notify_all();
}

Result<std::int64_t> EventLog::Append(const std::string& search_id, v1::SearchEvent event) {
  const std::string json = ToJson(search_id, event);
  auto seq = storage::SearchRepository(db_).AppendEvent(
      search_id, v1::SearchEvent::Kind_Name(event.kind()), json);
  if (!seq.ok()) return seq.status();
  Notify(search_id, *seq);
  if (listener_) listener_(search_id, event);
  return seq;
}

Result<std::int64_t> EventLog::AppendWithState(const std::string& search_id, v1::SearchEvent event,
                                               storage::SearchState state,
                                               const std::vector<std::string>& found,
                                               const std::string& message) {
  const std::string json = ToJson(search_id, event);
  auto seq = storage::SearchRepository(db_).UpdateWithEvent(
      search_id, state, found, message, v1::SearchEvent::Kind_Name(event.kind()), json);
  if (!seq.ok()) return seq.status();
  Notify(search_id, *seq);
  if (listener_) listener_(search_id, event);
  return seq;
}

Result<std::vector<v1::SearchEvent>> EventLog::After(const std::string& search_id,
                                                     std::int64_t after, int limit) {
  auto records = storage::SearchRepository(db_).EventsAfter(search_id, after, limit);
  if (!records.ok()) return records.status();
  std::vector<v1::SearchEvent> out;
  for (const auto& r : *records) {
    v1::SearchEvent e;
    if (!google::protobuf::util::JsonStringToMessage(r.payload_json, &e).ok()) {
      return Status(StatusCode::kDataLoss,
                    "event " + std::to_string(r.sequence) + " of " + search_id + " does not parse");
    }
    e.set_search_id(search_id);
    e.set_sequence(r.sequence);
    out.push_back(std::move(e));
  }
  return out;
}

void EventLog::WaitForNewer(const std::string& search_id, std::int64_t after,
                            std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] {
    auto it = last_.find(search_id);
    return (it != last_.end() && it->second > after) || halted_.count(search_id) > 0;
  });
}

void EventLog::Halt(const std::string& search_id, Status why) {
  {
    std::scoped_lock lock(mutex_);
    halted_.emplace(search_id, std::move(why));
  }
  changed_.notify_all();
}

void EventLog::ClearHalt(const std::string& search_id) {
  std::scoped_lock lock(mutex_);
  halted_.erase(search_id);
}

std::optional<Status> EventLog::Halted(const std::string& search_id) {
  std::scoped_lock lock(mutex_);
  auto it = halted_.find(search_id);
  if (it == halted_.end()) return std::nullopt;
  return it->second;
}

void SearchExecutor::Reap() {
  for (auto it = running_.begin(); it != running_.end();) {
    if (it->second->done) {
      it->second->thread.join();
      it = running_.erase(it);
    } else {
      ++it;
    }
  }
}

Result<storage::SearchRecord> SearchExecutor::Start(const StartRequest& request) {
  SEEKD_RETURN_IF_ERROR(ValidatePlanRequest(request.plan));
  if (request.robot.empty()) return Status::InvalidArgument("robot must name a robot");
  auto map = storage::MapRepository(db_).Get(request.plan.map);
  if (!map.ok()) return map.status();
  auto resolved_targets = ResolveTargets(db_, request.plan.targets);
  if (!resolved_targets.ok()) return resolved_targets.status();
  const std::vector<std::string>& targets = *resolved_targets;
  if (request.has_start && !map->info.Contains(request.plan.start)) {
    return Status::InvalidArgument("start lies outside map '" + map->name + "'");
  }
  // Starts are serialised here, and a robot is only freed (never taken) elsewhere, so checking
  // it under the lock makes a refused start store nothing.
  std::scoped_lock lock(mutex_);
  if (shut_down_) return Status::Unavailable("the server is shutting down");
  {
    auto robot = robots_.Get(request.robot);
    if (!robot.ok()) return robot.status();
    if (!robot->current_search.empty()) {
      return Status::FailedPrecondition("robot '" + request.robot + "' is busy with " +
                                        robot->current_search +
                                        "; cancel it or wait for it to end");
    }
  }
  Reap();
  nlohmann::json params = {
      {"distance", request.plan.distance == DistanceKind::kPath ? "path" : "euclidean"},
      {"stop_when_found", request.stop_when_found},
      {"seed", request.plan.seed}};
  if (request.has_start) {
    params["start"] = {request.plan.start.x(), request.plan.start.y(), request.start_yaw};
  }
  storage::NewSearch record{map->id,
                            request.robot,
                            targets,
                            std::string(planner::ToString(request.strategy)),
                            std::string(planner::ToString(request.plan.cost)),
                            params.dump()};
  auto search = storage::SearchRepository(db_).Create(record);
  if (!search.ok()) return search.status();
  auto robot = robots_.Acquire(request.robot, map->id, search->id);
  if (!robot.ok()) {
    (void)storage::SearchRepository(db_).Update(search->id, storage::SearchState::kFailed, {},
                                                robot.status().message());
    return robot.status();
  }
  StartRequest resolved = request;
  resolved.plan.map = map->id;
  resolved.plan.targets = targets;
  auto running = std::make_unique<Running>();
  Running* raw = running.get();
  running->thread = std::jthread([this, id = search->id, resolved, active = *robot,
                                  raw](std::stop_token st) { Run(st, id, resolved, active, raw); });
  running_[search->id] = std::move(running);
  spdlog::info("search {}: started on robot {} for {} on map {} ({}, {})", search->id,
               request.robot, fmt::join(targets, ","), map->id, planner::ToString(request.strategy),
               planner::ToString(request.plan.cost));
  return search;
}

Result<storage::SearchRecord> SearchExecutor::Cancel(const std::string& id) {
  auto search = storage::SearchRepository(db_).Get(id);
  if (!search.ok()) return search.status();
  std::scoped_lock lock(mutex_);
  if (auto it = running_.find(id); it != running_.end() && !it->second->done) {
    it->second->thread.request_stop();
    spdlog::info("search {}: cancel requested", id);
  }
  return search;
}

void SearchExecutor::Shutdown() {
  std::map<std::string, std::unique_ptr<Running>> running;
  {
    std::scoped_lock lock(mutex_);
    shut_down_ = true;
    running.swap(running_);
  }
  for (auto& [id, r] : running) {
    r->interrupted = true;
    r->thread.request_stop();
  }
  for (auto& [id, r] : running) r->thread.join();
}

void SearchExecutor::Run(std::stop_token stop, std::string id, StartRequest request,
                         ActiveRobot robot, Running* running) {
  // A cancel, a shutdown or an event that cannot be stored stops the robot at once, from the
  // thread that asks, whatever step is under way; the step then returns and the loop below
  // ends the search. `halt` is what the robot and the strategies obey.
  std::stop_source halt;
  std::stop_callback forward(stop, [&halt] { halt.request_stop(); });
  Status storage_failure;  // set once, by the first event that could not be stored
  std::stop_callback stop_robot(halt.get_token(), [&robot, &id] {
    spdlog::info("search {}: stop requested; telling robot {} to stop", id, robot.id);
    if (Status s = robot.robot->Stop(); !s.ok()) {
      spdlog::error("search {}: robot {} did not take the stop: {}", id, robot.id, s.message());
    }
  });
  const std::stop_token halted = halt.get_token();
  const double t0 = robot.clock->NowS();
  std::set<std::string> found;
  int done = 0, total = 0;
  hw::Pose2D pose;
  auto deadline = [&](double expected_s) {
    return std::chrono::steady_clock::now() +
           std::chrono::milliseconds(static_cast<long>(
               (robot.call_timeout_s + robot.wall_per_robot_s * expected_s) * 1000));
  };
  auto event = [&](v1::SearchEvent::Kind kind) {
    v1::SearchEvent e;
    e.set_kind(kind);
    e.set_elapsed_s(robot.clock->NowS() - t0);
    SetPose(pose, e.mutable_robot_pose());
    e.set_locations_done(done);
    e.set_locations_total(total);
    for (const auto& f : found) e.add_found(f);
    return e;
  };
  // No motion that is not recorded: the first event that cannot be stored halts the search.
  auto stored = [&](const Result<std::int64_t>& seq, std::string_view what) {
    if (seq.ok() || !storage_failure.ok()) return;
    spdlog::error("search {}: cannot store {}; stopping the search: {}", id, what,
                  seq.status().message());
    storage_failure = seq.status();
    log_.Halt(id, Status::Unavailable("search " + id + " stopped: its events cannot be stored (" +
                                      seq.status().message() +
                                      "); its final state is stored once there is space"));
    halt.request_stop();
  };
  auto emit = [&](v1::SearchEvent e) { stored(log_.Append(id, std::move(e)), "an event"); };
  auto set_state = [&](storage::SearchState state, const std::string& message) {
    std::vector<std::string> found_list(found.begin(), found.end());
    v1::SearchEvent e =
        event(storage::IsFinal(state) ? v1::SearchEvent::FINISHED : v1::SearchEvent::STATE_CHANGED);
    e.set_state(StateToProto(state));
    e.set_message(message);
    stored(log_.AppendWithState(id, std::move(e), state, found_list, message), "a state change");
  };
  // The final state is retried until it is stored; at a shutdown the next start writes it
  // (INTERRUPTED, from the stored events).
  auto store_final = [&](storage::SearchState state, const std::string& message) -> bool {
    std::vector<std::string> found_list(found.begin(), found.end());
    for (int attempt = 0;; ++attempt) {
      v1::SearchEvent e = event(v1::SearchEvent::FINISHED);
      e.set_state(StateToProto(state));
      e.set_message(message);
      auto seq = log_.AppendWithState(id, std::move(e), state, found_list, message);
      if (seq.ok()) break;
      if (attempt == 0) {
        spdlog::error("search {}: cannot store its final state {}; retrying: {}", id,
                      storage::ToString(state), seq.status().message());
      }
      if (running->interrupted) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    log_.ClearHalt(id);
    return true;
  };
  auto refresh_pose = [&] {
    auto p = robot.robot->GetPose(deadline(0));
    if (p.ok()) pose = *p;
  };
  auto finish = [&](storage::SearchState state, std::string message) {
    // Free the robot before announcing the end: a client that starts the next search as soon
    // as it sees FINISHED must find the robot idle. This thread does not touch it again.
    robots_.Release(robot.id);
    if (!storage_failure.ok()) {
      state = storage::SearchState::kFailed;
      message = "stopped: events could not be stored (" + storage_failure.message() + ")";
    }
    if (store_final(state, message)) {
      spdlog::info("search {}: {} ({}), found {} of {}", id, storage::ToString(state), message,
                   found.size(), request.plan.targets.size());
    } else {
      spdlog::warn(
          "search {}: final state {} not stored before the shutdown; the next start "
          "records it as INTERRUPTED",
          id, storage::ToString(state));
    }
    running->done = true;
  };
  auto stopped_state = [&] {
    return running->interrupted ? storage::SearchState::kInterrupted
                                : storage::SearchState::kCancelled;
  };

  set_state(storage::SearchState::kPlanning, "");
  if (request.has_start && robot.sim) {
    robot.sim->Teleport({request.plan.start.x(), request.plan.start.y(), request.start_yaw});
  }
  refresh_pose();
  request.plan.start = pose.xy();
  request.plan.strategy = request.strategy;
  request.plan.strategy_options = request.strategy_options;
  auto plan = MakePlan(db_, costmaps_, request.plan);
  if (!plan.ok()) {
    finish(storage::SearchState::kFailed, plan.status().message());
    return;
  }
  total = static_cast<int>(plan->plan.steps.size());
  auto order_event = [&](v1::SearchEvent::Kind kind, const PlanOutcome& p) {
    v1::SearchEvent e = event(kind);
    for (const auto& s : p.plan.steps) e.add_order(p.locations[s.location].spec.name);
    for (const auto& o : p.plan.omitted) {
      if (!e.message().empty()) e.set_message(e.message() + "; ");
      e.set_message(e.message() + "left out " + p.locations[o.location].spec.name + ": " +
                    std::string(planner::ToString(o.reason)));
    }
    emit(std::move(e));
  };
  order_event(v1::SearchEvent::PLAN_MADE, *plan);
  set_state(storage::SearchState::kRunning, "");
  std::mt19937_64 rng(request.plan.seed * 2654435761u + 17);
  auto all_found = [&] { return found.size() == request.plan.targets.size(); };
  // The expected-time planner's belief: P(target k at location), updated by Bayes' rule after
  // each search, with a second search of a location where a weak detection was made.
  const bool bayes = request.plan.cost == planner::CostFunction::kExpectedTime;
  std::map<std::string, std::vector<double>> belief = plan->probabilities;
  std::set<std::string> weak;       // targets reported below min_confidence at this location
  std::set<std::string> revisited;  // location ids searched a second time

  while (!plan->plan.steps.empty()) {
    if (halted.stop_requested()) {
      finish(stopped_state(),
             "stopped before " + plan->locations[plan->plan.steps[0].location].spec.name);
      return;
    }
    const planner::PlanStep& step = plan->plan.steps.front();
    const storage::LocationRecord& location = plan->locations[step.location];
    request.plan.exclude_location_ids.insert(location.id);
    const Eigen::Vector2d centre = maps::Centroid(location.spec.polygon);
    const hw::Pose2D goal{
        step.viewpoint.x(), step.viewpoint.y(),
        std::atan2(centre.y() - step.viewpoint.y(), centre.x() - step.viewpoint.x())};
    v1::SearchEvent nav = event(v1::SearchEvent::NAVIGATING);
    nav.set_location_id(location.id);
    nav.set_location_name(location.spec.name);
    nav.set_message("to (" + std::to_string(goal.x).substr(0, 5) + ", " +
                    std::to_string(goal.y).substr(0, 5) + ")");
    emit(std::move(nav));
    const Status reached = robot.robot->NavigateTo(goal, deadline(step.distance_m / 0.05), halted);
    refresh_pose();
    if (halted.stop_requested()) {
      finish(stopped_state(), "stopped on the way to " + location.spec.name);
      return;
    }
    std::string ended;
    weak.clear();
    if (!reached.ok()) {
      v1::SearchEvent skipped = event(v1::SearchEvent::VIEWPOINT_SKIPPED);
      skipped.set_location_id(location.id);
      skipped.set_location_name(location.spec.name);
      skipped.set_message(reached.ToString());
      emit(std::move(skipped));
      spdlog::warn("search {}: viewpoint of {} skipped: {}", id, location.spec.name,
                   reached.ToString());
      ended = "viewpoint not reached";
    } else {
      v1::SearchEvent arrived = event(v1::SearchEvent::ARRIVED);
      arrived.set_location_id(location.id);
      arrived.set_location_name(location.spec.name);
      emit(std::move(arrived));
      planner::StrategyContext ctx{
          location.spec.name,
          location.spec.polygon,
          request.plan.targets,
          *robot.robot,
          *robot.detector,
          *plan->costmap,
          rng,
          halted,
          deadline,
          [&](const planner::StrategyEvent& se) {
            pose = se.pose;
            bool newly_found = false;
            v1::SearchEvent e;
            switch (se.kind) {
              case planner::StrategyEvent::Kind::kLooked: {
                e = event(se.detections.empty() ? v1::SearchEvent::LOOKED
                                                : v1::SearchEvent::DETECTION);
                for (const auto& d : se.detections) {
                  auto* out = e.add_detections();
                  out->set_object(d.object);
                  out->set_confidence(d.confidence);
                  out->mutable_position()->set_x(d.position.x());
                  out->mutable_position()->set_y(d.position.y());
                  out->set_accepted(d.confidence >= request.min_confidence);
                  if (!out->accepted()) weak.insert(d.object);
                  if (out->accepted() && !found.count(d.object)) {
                    found.insert(d.object);
                    newly_found = true;
                    spdlog::info("search {}: found {} at {} (confidence {:.2f})", id, d.object,
                                 location.spec.name, d.confidence);
                  }
                }
                e.clear_found();
                for (const auto& f : found) e.add_found(f);
                break;
              }
              case planner::StrategyEvent::Kind::kPointSkipped:
                e = event(v1::SearchEvent::VIEWPOINT_SKIPPED);
                break;
              default:
                e = event(v1::SearchEvent::NOTE);
                break;
            }
            e.set_location_id(location.id);
            e.set_location_name(location.spec.name);
            if (!se.message.empty()) e.set_message(se.message);
            if (newly_found) {
              // The search's found list changes with the event that says so.
              stored(log_.AppendWithState(id, std::move(e), storage::SearchState::kRunning,
                                          std::vector<std::string>(found.begin(), found.end()), ""),
                     "a detection");
            } else {
              emit(std::move(e));
            }
          },
          [&] { return request.stop_when_found && all_found(); }};
      const planner::StrategyReport report =
          planner::SearchLocation(request.strategy, ctx, request.strategy_options);
      refresh_pose();
      ended = report.ended_because;
      if (report.status.code() == StatusCode::kCancelled || halted.stop_requested()) {
        finish(stopped_state(), "stopped while searching " + location.spec.name);
        return;
      }
      if (!report.status.ok()) {
        ended = "step failed: " + report.status.ToString();
        spdlog::warn("search {}: searching {} failed: {}", id, location.spec.name,
                     report.status.ToString());
      }
    }
    ++done;
    v1::SearchEvent location_done = event(v1::SearchEvent::LOCATION_DONE);
    location_done.set_location_id(location.id);
    location_done.set_location_name(location.spec.name);
    location_done.set_message(ended);
    emit(std::move(location_done));
    if (request.stop_when_found && all_found()) break;
    if (bayes && reached.ok() && belief.count(location.id)) {
      std::vector<std::string> ids;
      for (const auto& [lid, p] : belief) ids.push_back(lid);
      const size_t j =
          static_cast<size_t>(std::find(ids.begin(), ids.end(), location.id) - ids.begin());
      bool search_again = false;
      for (size_t t = 0; t < request.plan.targets.size(); ++t) {
        const std::string& target = request.plan.targets[t];
        std::vector<double> column;
        for (const auto& lid : ids) column.push_back(belief[lid][t]);
        if (found.count(target)) {
          std::fill(column.begin(), column.end(), 0.0);  // nothing left to find
        } else {
          planner::Belief b(std::move(column));
          if (weak.count(target)) {
            b.Detection(j, request.plan.detector);
            search_again = true;
          } else {
            b.Miss(j, request.plan.detector);
          }
          column = b.p();
        }
        for (size_t i = 0; i < ids.size(); ++i) belief[ids[i]][t] = column[i];
      }
      if (search_again && revisited.insert(location.id).second) {
        request.plan.exclude_location_ids.erase(location.id);
        spdlog::info("search {}: weak detection at {}; it may be searched again", id,
                     location.spec.name);
      }
      request.plan.belief = belief;
    }
    // Replan the rest from where the robot is, with the same cost function.
    request.plan.start = pose.xy();
    auto next = MakePlan(db_, costmaps_, request.plan);
    if (!next.ok()) {
      // The robot may stand where the costmap says it cannot (e.g. mis-localised): plan from
      // the last viewpoint instead.
      request.plan.start = step.viewpoint;
      next = MakePlan(db_, costmaps_, request.plan);
    }
    if (!next.ok()) {
      finish(storage::SearchState::kFailed, "replanning failed: " + next.status().message());
      return;
    }
    plan = std::move(next);
    total = done + static_cast<int>(plan->plan.steps.size());
    if (!plan->plan.steps.empty()) order_event(v1::SearchEvent::REPLANNED, *plan);
  }
  if (all_found()) {
    finish(storage::SearchState::kSucceeded, "found every target");
  } else {
    finish(storage::SearchState::kExhausted, "searched every location; found " +
                                                 std::to_string(found.size()) + " of " +
                                                 std::to_string(request.plan.targets.size()));
  }
}

}  // namespace seekd::server
