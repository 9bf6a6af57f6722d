#include "seekd/server/executor.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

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
  if (!request.robots.empty()) params["robots"] = request.robots;
  for (const auto& s : request.starts) params["starts"].push_back({s.x, s.y, s.yaw});
  return params.dump();
}

// A request on several robots: each named once, with a start each or none, on the map.
Status CheckTeam(const StartRequest& request, const storage::MapRecord& map) {
  if (request.robots.empty()) {
    if (request.robot.empty()) return Status::InvalidArgument("robot must name a robot");
    return Status::Ok();
  }
  if (!request.robot.empty()) {
    return Status::InvalidArgument("set robot for one robot or robots for several, not both");
  }
  if (request.robots.size() > search::kMaxTeam) {
    return Status::InvalidArgument("a search runs on at most " + std::to_string(search::kMaxTeam) +
                                   " robots, got " + std::to_string(request.robots.size()));
  }
  std::set<std::string> seen;
  for (const auto& robot : request.robots) {
    if (robot.empty()) return Status::InvalidArgument("robots must not hold an empty name");
    if (!seen.insert(robot).second) {
      return Status::InvalidArgument("robot '" + robot + "' is named twice in robots");
    }
  }
  if (request.has_start) {
    return Status::InvalidArgument("with robots, give each robot's start in starts, not start");
  }
  if (!request.starts.empty() && request.starts.size() != request.robots.size()) {
    return Status::InvalidArgument("starts must hold one pose per robot (" +
                                   std::to_string(request.robots.size()) + "), got " +
                                   std::to_string(request.starts.size()));
  }
  for (size_t i = 0; i < request.starts.size(); ++i) {
    const Pose2D& s = request.starts[i];
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.yaw)) {
      return Status::InvalidArgument("starts[" + std::to_string(i) + "] must be finite");
    }
    SEEKD_RETURN_IF_ERROR(
        search::CheckStartOnMap(map, s.xy()).WithPrefix("starts[" + std::to_string(i) + "]"));
  }
  return Status::Ok();
}

// A team of one is a search on that robot, placed at its start.
StartRequest Folded(StartRequest request) {
  if (request.robots.size() != 1 || request.starts.size() > 1 || !request.robot.empty() ||
      request.has_start) {
    return request;
  }
  request.robot = request.robots[0];
  if (!request.starts.empty()) {
    request.has_start = true;
    request.plan.start = request.starts[0].xy();
    request.start_yaw = request.starts[0].yaw;
  }
  request.robots.clear();
  request.starts.clear();
  return request;
}

// The robots a request names: one, or several.
std::vector<std::string> RobotsOf(const StartRequest& request) {
  return request.robots.empty() ? std::vector<std::string>{request.robot} : request.robots;
}

}  // namespace

Result<storage::SearchRecord> SearchExecutor::Start(const StartRequest& asked) {
  const StartRequest request = Folded(asked);
  SEEKD_RETURN_IF_ERROR(ValidatePlanRequest(request.plan));
  if (request.robots.empty() && request.robot.empty()) {
    return Status::InvalidArgument("robot must name a robot (or robots several)");
  }
  SEEKD_ASSIGN_OR_RETURN(const auto map, storage::MapRepository(db_).Get(request.plan.map));
  SEEKD_ASSIGN_OR_RETURN(const auto targets, ResolveTargets(db_, request.plan.targets));
  if (request.has_start && !map.info.Contains(request.plan.start)) {
    return Status::InvalidArgument("start lies outside map '" + map.name + "'");
  }
  SEEKD_RETURN_IF_ERROR(CheckTeam(request, map));
  const std::vector<std::string> robot_ids = RobotsOf(request);
  for (const auto& robot : robot_ids) SEEKD_RETURN_IF_ERROR(robots_.CheckTargets(robot, targets));
  // Starts are serialised here, and a robot is only freed (never taken) elsewhere, so checking
  // them under the lock makes a refused start store nothing.
  std::scoped_lock lock(mutex_);
  if (shut_down_) return Status::Unavailable("the server is shutting down");
  for (const auto& robot : robot_ids) SEEKD_RETURN_IF_ERROR(RequireIdle(robots_, robot));
  Reap();
  storage::NewSearch record{map.id,
                            robot_ids.front(),
                            targets,
                            std::string(planner::ToString(request.strategy)),
                            std::string(planner::ToString(request.plan.cost)),
                            StoredParameters(request),
                            request.started_by};
  SEEKD_ASSIGN_OR_RETURN(auto search, storage::SearchRepository(db_).Create(record));
  auto robots = AcquireAll(robot_ids, map.id, search.id);
  if (!robots.ok()) return robots.status();
  if (on_start_) on_start_(search);
  StartRequest resolved = request;
  resolved.plan.map = map.id;
  resolved.plan.targets = targets;
  auto running = std::make_unique<Running>();
  Running* raw = running.get();
  running->thread = std::jthread([this, id = search.id, resolved, active = std::move(*robots),
                                  raw](std::stop_token st) { Run(st, id, resolved, active, raw); });
  running_[search.id] = std::move(running);
  SPDLOG_INFO("search {}: started on robot {} for {} on map {} ({}, {})", search.id,
              fmt::join(robot_ids, ","), fmt::join(targets, ","), map.id,
              planner::ToString(request.strategy), planner::ToString(request.plan.cost));
  return search;
}

// Every robot of a search, or none: a robot that cannot be taken frees those taken before it
// and fails the search's record.
Result<std::vector<search::SearchRobot>> SearchExecutor::AcquireAll(
    const std::vector<std::string>& robot_ids, const std::string& map_id,
    const std::string& search_id) {
  std::vector<search::SearchRobot> taken;
  for (const auto& id : robot_ids) {
    auto robot = robots_.Acquire(id, map_id, search_id);
    if (!robot.ok()) {
      for (const auto& t : taken) robots_.Release(t.id);
      (void)storage::SearchRepository(db_).Update(search_id, storage::SearchState::kFailed, {},
                                                  robot.status().message());
      return robot.status();
    }
    taken.push_back(std::move(*robot));
  }
  return taken;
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
                         std::vector<search::SearchRobot> robots, Running* running) {
  const log::ScopedSearch log_context(id);  // this thread's log lines name the search
  LogSink events(log_, id);
  StoredHome home(db_, costmaps_, robots_);
  search::SearchRun(search::RunContext{home, costmaps_, events, *calendar_}, std::move(id),
                    std::move(request), std::move(robots), std::move(stop), running->interrupted)
      .Execute();
  running->done = true;
}

}  // namespace seekd::server
