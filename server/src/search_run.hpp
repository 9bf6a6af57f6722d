#pragma once
// One search on its own thread (SearchExecutor starts it): plan, then for each location drive
// to its viewpoint (with bounded recoveries when that fails), search it with the strategy,
// update the belief, replan from where the robot is; once the plan is done, retry the
// locations it could not reach. Every event is stored before anyone hears of it; the first
// that cannot be stored stops the robot.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "seekd/search/event_sink.hpp"
#include "seekd/search/strategies.hpp"
#include "seekd/server/executor.hpp"

namespace seekd::server {

// What a run borrows from its executor.
struct RunContext {
  storage::Database& db;
  CostmapCache& costmaps;
  RobotRegistry& robots;
  search::EventSink& events;  // where the run's events go, stored before anyone hears of them
  const Clock& calendar;  // dates the memory of objects
};

class SearchRun {
 public:
  SearchRun(RunContext ctx, std::string id, StartRequest request, ActiveRobot robot,
            std::stop_token stop, const std::atomic<bool>& interrupted);
  SearchRun(const SearchRun&) = delete;
  SearchRun& operator=(const SearchRun&) = delete;

  // Runs the search to its end; its final state is stored, unless the server stops first.
  void Execute();

 private:
  // A location the robot has not managed to search yet.
  struct Unreached {
    std::string name;
    std::string reason;
    int attempts = 0;
    std::vector<Eigen::Vector2d> viewpoints;  // tried and failed
  };
  // After a location: go on with the plan; done (every target found, or the robot stuck: the
  // outcome follows); ended (stopped, or replanning failed: the final state is stored).
  enum class Next { kGoOn, kDone, kEnded };

  hw::Deadline DeadlineFor(double expected_robot_s) const;
  SearchEvent Event(EventKind kind) const;
  SearchEvent LocationEvent(EventKind kind, const storage::LocationRecord& location) const;
  void Stored(const Status& status, std::string_view what);
  void Emit(SearchEvent event);
  Status Recorded();  // stores the posted events; their failure halts the search
  SearchEvent StateEvent(EventKind kind, SearchState state, const std::string& message) const;
  void SetState(SearchState state, const std::string& message);
  bool StoreFinal(SearchState state, const std::string& message);
  Memory Outcomes() const;
  void Finish(SearchState state, std::string message);
  void FinishWithOutcome();
  SearchState StoppedState() const;
  void RefreshPose();
  void OrderEvent(EventKind kind);

  bool MakeFirstPlan();
  Next VisitNext();
  Status Navigate(const storage::LocationRecord& location, Pose2D& goal, double distance_m,
                  const std::vector<Eigen::Vector2d>& alternatives);
  Status AwaitDriver(const storage::LocationRecord& location, const Pose2D& goal,
                     const Status& failure);
  Status Recover(const storage::LocationRecord& location, Pose2D& goal,
                 const std::vector<Eigen::Vector2d>& alternatives, const Status& failure);
  hw::Deadline NavigationDeadline(const Pose2D& goal) const;
  // The robot's NavigateTo, with the pose reported while it drives.
  Status DriveTo(const storage::LocationRecord& location, const Pose2D& goal,
                 hw::Deadline deadline);
  void SetReporting(const storage::LocationRecord* location);
  void ReportPoses(std::stop_token stop);
  void ReportPose(const storage::LocationRecord& location, Pose2D& told,
                  std::chrono::milliseconds timeout);
  std::optional<Pose2D> OtherViewpoint(const storage::LocationRecord& location,
                                           const Pose2D& goal,
                                           const std::vector<Eigen::Vector2d>& alternatives) const;
  std::string SearchAt(const storage::LocationRecord& location, Next& next, bool& partly);
  void HearStrategy(const storage::LocationRecord& location, const search::StrategyEvent& se);
  bool AddDetections(const storage::LocationRecord& location, const search::StrategyEvent& se,
                     SearchEvent& e, Memory& memory);
  void KeepPhoto(const hw::Detection& d, EventDetection& out);
  std::string Outside(const storage::LocationRecord& location, const Eigen::Vector2d& p) const;
  void UpdateBelief(const storage::LocationRecord& location);
  bool Replan(std::optional<Eigen::Vector2d> fallback_start);
  void UpdateOmitted();
  bool RetryUnreached(bool& ended);
  std::string UnsearchedSummary() const;

  RunContext ctx_;
  std::string id_;
  StartRequest request_;
  ActiveRobot robot_;
  const std::atomic<bool>& interrupted_;
  // A cancel or a shutdown (the thread's stop token), or an event that cannot be stored, stops
  // the robot at once from the thread that asks; `halt_` is what the robot and strategies obey.
  std::stop_source halt_;
  std::stop_callback<std::function<void()>> forward_;
  std::stop_callback<std::function<void()>> stop_robot_;
  Status storage_failure_;

  double t0_ = 0;
  std::set<std::string> found_;
  struct FoundAt {
    std::string location;             // the location's name
    std::vector<std::string> missed;  // the locations searched in full before the find
  };
  std::map<std::string, FoundAt> found_at_;  // by target
  std::vector<std::string> searched_;        // names of the locations searched in full
  int done_ = 0, total_ = 0;
  Pose2D pose_;
  std::optional<World> world_;  // loaded at the first plan
  SearchProgress progress_;      // what the replans leave out and the belief they plan on
  PlanOutcome plan_;
  std::mt19937_64 rng_;
  // The expected-time planner's belief (progress_.belief) is updated by Bayes' rule.
  bool bayes_ = false;
  std::set<std::string> weak_;       // targets seen below min_confidence at this location
  std::set<std::string> revisited_;  // location ids searched a second time
  bool reached_ = false;             // the current location's viewpoint was reached
  std::optional<Eigen::Vector2d> last_viewpoint_;  // of the last location visited
  std::map<std::string, Unreached> unreached_;     // by location id
  // Locations the planner leaves out although a target may be there: id -> (name, why).
  std::map<std::string, std::pair<std::string, std::string>> omitted_;
  int failed_in_a_row_ = 0;  // navigations that failed, recoveries included
  // Robot time lost to recoveries: their actions and the navigations after them that failed.
  double recovery_s_ = 0;
  std::string stuck_;  // set when the robot is taken to be stuck
  bool off_map_reported_ = false;
  // The pose reporter: one thread for the run, reporting while a DriveTo waits for the robot.
  struct Reporter {
    std::mutex mutex;
    std::condition_variable_any changed;
    const storage::LocationRecord* location = nullptr;  // set while driving there
    std::uint64_t drive = 0;                            // counts the drives
    bool busy = false;                                  // telling a pose
  };
  Reporter reporter_;
  std::jthread reporter_thread_;  // last: stopped and joined before the rest goes
};

}  // namespace seekd::server
