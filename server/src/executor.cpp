#include "seekd/server/executor.hpp"

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/time_util.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "search_run.hpp"
#include "seekd/storage/repositories.hpp"

namespace seekd::server {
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
                                               const std::string& message,
                                               const std::string& unsearched_json) {
  const std::string json = ToJson(search_id, event);
  auto seq = storage::SearchRepository(db_).UpdateWithEvent(
      search_id, state, found, message, v1::SearchEvent::Kind_Name(event.kind()), json,
      unsearched_json);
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
  SEEKD_RETURN_IF_ERROR(robots_.CheckTargets(request.robot, targets));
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
                            params.dump(),
                            request.started_by};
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
  SearchRun(RunContext{db_, costmaps_, robots_, log_}, std::move(id), std::move(request),
            std::move(robot), std::move(stop), running->interrupted)
      .Execute();
  running->done = true;
}

}  // namespace seekd::server
