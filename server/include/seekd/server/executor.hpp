#pragma once
// Runs searches: one search = one robot following a plan, searching each location with a
// strategy, replanning after each (or several robots sharing the plan and the belief). Every event
// is written to SQLite before any watcher hears of it.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "seekd/core/clock.hpp"
#include "seekd/planner/strategy.hpp"
#include "seekd/search/search_run.hpp"
#include "seekd/server/event_log.hpp"
#include "seekd/server/planning.hpp"
#include "seekd/server/robots.hpp"
#include "seekd/storage/search_repository.hpp"
#include "seekd/v1/search.pb.h"

namespace seekd::server {

using search::RecoveryOptions;
using search::StartRequest;

class SearchExecutor {
 public:
  // `calendar` dates what searches remember (Unix seconds by default).
  SearchExecutor(storage::Database& db, CostmapCache& costmaps, RobotRegistry& robots,
                 EventLog& log, Clock::Ptr calendar = std::make_shared<SystemClock>())
      : db_(db), costmaps_(costmaps), robots_(robots), log_(log), calendar_(std::move(calendar)) {}
  ~SearchExecutor() { Shutdown(); }

  // Validates, stores the search (PENDING) and starts it. Errors as StartSearch's.
  [[nodiscard]] Result<storage::SearchRecord> Start(const StartRequest& request);
  // Asks a running search to stop. NOT_FOUND for an unknown search.
  [[nodiscard]] Result<storage::SearchRecord> Cancel(const std::string& id);
  // Stops every running search; they end INTERRUPTED. Safe to call twice.
  void Shutdown();
  const Clock& calendar() const { return *calendar_; }
  RobotRegistry& robots() { return robots_; }
  // Told of each search started (its record), before it runs; set before the first start.
  using StartObserver = std::function<void(const storage::SearchRecord& search)>;
  void SetStartObserver(StartObserver observer) { on_start_ = std::move(observer); }

 private:
  struct Running {
    std::jthread thread;
    std::atomic<bool> done{false};
    std::atomic<bool> interrupted{false};
  };
  void Run(std::stop_token stop, std::string id, StartRequest request,
           std::vector<search::SearchRobot> robots, Running* running);
  Result<std::vector<search::SearchRobot>> AcquireAll(const std::vector<std::string>& robot_ids,
                                                      const std::string& map_id,
                                                      const std::string& search_id);
  void Reap();  // joins the threads of finished searches

  storage::Database& db_;
  CostmapCache& costmaps_;
  RobotRegistry& robots_;
  EventLog& log_;
  Clock::Ptr calendar_;
  StartObserver on_start_;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Running>> running_;
  bool shut_down_ = false;
};

}  // namespace seekd::server
