#pragma once
// Runs searches: one search = one robot following a plan, searching each location with a
// strategy, replanning after each. Every event is written to SQLite before any watcher hears
// of it.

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
#include "seekd/server/event_log.hpp"
#include "seekd/server/planning.hpp"
#include "seekd/server/robots.hpp"
#include "seekd/storage/search_repository.hpp"
#include "seekd/v1/search.pb.h"

namespace seekd::server {

// What a search does when the robot cannot reach a viewpoint (v1::Recovery).
struct RecoveryOptions {
  bool enabled = true;         // re-localise, turn, back up, retrying after each
  int location_attempts = 2;   // tries per location, the first included
  double retry_backoff_s = 5;  // robot seconds before the retries
  int stuck_after = 3;         // failed navigations in a row that end the search
};

struct StartRequest {
  PlanRequest plan;  // map, targets, start, cost, distance, parameters
  bool has_start = false;
  double start_yaw = 0;  // rad, the heading the robot is placed with when has_start
  std::string robot;
  planner::Strategy strategy = planner::Strategy::kStepByStep;
  planner::StrategyOptions strategy_options;
  bool stop_when_found = false;
  double min_confidence = 0.5;  // detections at or above count as found
  // m: a detection placed farther than this outside the polygon of the location being searched
  // is not counted as found there (an object seen on the next piece of furniture, or a pose
  // that puts it in the wrong place); the tolerance covers localisation error and the object's
  // size.
  double placement_tolerance_m = 0.5;
  RecoveryOptions recovery;
  std::string started_by;  // the caller's token name, for the audit trail
};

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

 private:
  struct Running {
    std::jthread thread;
    std::atomic<bool> done{false};
    std::atomic<bool> interrupted{false};
  };
  void Run(std::stop_token stop, std::string id, StartRequest request, ActiveRobot robot,
           Running* running);
  void Reap();  // joins the threads of finished searches

  storage::Database& db_;
  CostmapCache& costmaps_;
  RobotRegistry& robots_;
  EventLog& log_;
  Clock::Ptr calendar_;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Running>> running_;
  bool shut_down_ = false;
};

}  // namespace seekd::server
