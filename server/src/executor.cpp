#include "seekd/server/executor.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "log_sink.hpp"
#include "seekd/core/log.hpp"
#include "seekd/storage/image_repository.hpp"
#include "seekd/storage/repositories.hpp"

namespace seekd::server {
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

namespace {

// The home a search runs in: the server's database and robots.
class StoredHome final : public search::Home {
 public:
  StoredHome(storage::Database& db, CostmapCache& costmaps, RobotRegistry& robots)
      : db_(db), costmaps_(costmaps), robots_(robots) {}
  Result<World> LoadWorld(const PlanRequest& request) override {
    return server::LoadWorld(db_, costmaps_, request);
  }
  Result<std::string> KeepPhoto(const std::string& search_id, const std::string& object,
                                const std::string& jpeg, double taken_at_s) override {
    return storage::ImageRepository(db_).AddPhoto(search_id, object, jpeg, taken_at_s);
  }
  void ReleaseRobot(const std::string& robot_id) override { robots_.Release(robot_id); }

 private:
  storage::Database& db_;
  CostmapCache& costmaps_;
  RobotRegistry& robots_;
};

Status RequireIdle(RobotRegistry& robots, const std::string& robot_id) {
  SEEKD_ASSIGN_OR_RETURN(const auto robot, robots.Get(robot_id));
  if (robot.current_search.empty()) return Status::Ok();
  return Status::FailedPrecondition("robot '" + robot_id + "' is busy with " +
                                    robot.current_search + "; cancel it or wait for it to end");
}

// What the search record keeps of the request, beyond its columns.
std::string StoredParameters(const StartRequest& request) {
  nlohmann::json params = {
      {"distance", request.plan.distance == DistanceKind::kPath ? "path" : "euclidean"},
      {"stop_when_found", request.stop_when_found},
      {"seed", request.plan.seed}};
  if (request.has_start) {
    params["start"] = {request.plan.start.x(), request.plan.start.y(), request.start_yaw};
  }
  return params.dump();
}

}  // namespace

Result<storage::SearchRecord> SearchExecutor::Start(const StartRequest& request) {
  SEEKD_RETURN_IF_ERROR(ValidatePlanRequest(request.plan));
  if (request.robot.empty()) return Status::InvalidArgument("robot must name a robot");
  SEEKD_ASSIGN_OR_RETURN(const auto map, storage::MapRepository(db_).Get(request.plan.map));
  SEEKD_ASSIGN_OR_RETURN(const auto targets, ResolveTargets(db_, request.plan.targets));
  if (request.has_start && !map.info.Contains(request.plan.start)) {
    return Status::InvalidArgument("start lies outside map '" + map.name + "'");
  }
  SEEKD_RETURN_IF_ERROR(robots_.CheckTargets(request.robot, targets));
  // Starts are serialised here, and a robot is only freed (never taken) elsewhere, so checking
  // it under the lock makes a refused start store nothing.
  std::scoped_lock lock(mutex_);
  if (shut_down_) return Status::Unavailable("the server is shutting down");
  SEEKD_RETURN_IF_ERROR(RequireIdle(robots_, request.robot));
  Reap();
  storage::NewSearch record{map.id,
                            request.robot,
                            targets,
                            std::string(planner::ToString(request.strategy)),
                            std::string(planner::ToString(request.plan.cost)),
                            StoredParameters(request),
                            request.started_by};
  SEEKD_ASSIGN_OR_RETURN(auto search, storage::SearchRepository(db_).Create(record));
  auto robot = robots_.Acquire(request.robot, map.id, search.id);
  if (!robot.ok()) {
    (void)storage::SearchRepository(db_).Update(search.id, storage::SearchState::kFailed, {},
                                                robot.status().message());
    return robot.status();
  }
  if (on_start_) on_start_(search);
  StartRequest resolved = request;
  resolved.plan.map = map.id;
  resolved.plan.targets = targets;
  auto running = std::make_unique<Running>();
  Running* raw = running.get();
  running->thread = std::jthread([this, id = search.id, resolved, active = *robot,
                                  raw](std::stop_token st) { Run(st, id, resolved, active, raw); });
  running_[search.id] = std::move(running);
  SPDLOG_INFO("search {}: started on robot {} for {} on map {} ({}, {})", search.id, request.robot,
              fmt::join(targets, ","), map.id, planner::ToString(request.strategy),
              planner::ToString(request.plan.cost));
  return search;
}

Result<storage::SearchRecord> SearchExecutor::Cancel(const std::string& id) {
  SEEKD_ASSIGN_OR_RETURN(auto search, storage::SearchRepository(db_).Get(id));
  std::scoped_lock lock(mutex_);
  if (auto it = running_.find(id); it != running_.end() && !it->second->done) {
    it->second->thread.request_stop();
    SPDLOG_INFO("search {}: cancel requested", id);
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
                         search::SearchRobot robot, Running* running) {
  const log::ScopedSearch log_context(id);  // this thread's log lines name the search
  LogSink events(log_, id);
  StoredHome home(db_, costmaps_, robots_);
  search::SearchRun(search::RunContext{home, costmaps_, events, *calendar_}, std::move(id),
                    std::move(request), std::move(robot), std::move(stop), running->interrupted)
      .Execute();
  running->done = true;
}

}  // namespace seekd::server
