#pragma once
// One search, run to its end on the thread that calls Execute: plan, then for each location
// drive to its viewpoint (with bounded recoveries when that fails), search it with the
// strategy, update the belief, replan from where the robot is; once the plan is done, retry the
// locations it could not reach. Every event goes through the run's sink and is stored before
// anyone hears of it; the first that cannot be stored stops the robot.
//
// The run is four parts (search/src): the recorder (the events and the search's state), the
// pose reporter (POSE events while the robot drives), the navigator (a drive to a viewpoint,
// with its recoveries) and the loop (this class: planning, searching, replanning, the outcome).

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "seekd/core/clock.hpp"
#include "seekd/core/pose.hpp"
#include "seekd/core/status.hpp"
#include "seekd/hw/detector.hpp"
#include "seekd/hw/robot_adapter.hpp"
#include "seekd/maps/visibility.hpp"
#include "seekd/planner/strategy.hpp"
#include "seekd/search/event_sink.hpp"
#include "seekd/search/planning.hpp"

namespace seekd::search {

// What a search does when the robot cannot reach a viewpoint.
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
  // A search on several robots (instead of `robot`), and where each is placed (empty: each
  // starts where it stands; else one per robot).
  std::vector<std::string> robots;
  std::vector<Pose2D> starts;
  bool team = false;  // set on each robot's part of a search on several
};

// The robot a search drives: adapters whose every call has a deadline, and the clock its time
// is measured on.
struct SearchRobot {
  std::string id;
  hw::RobotAdapter::Ptr robot;
  hw::Detector::Ptr detector;
  Clock::Ptr clock;
  double call_timeout_s = 30;
  // Wall seconds allowed per second of expected robot time, on top of call_timeout_s: 1.5 for
  // a real robot, 2 / time_scale for a paced simulator, 0 when robot time costs no wall time.
  double wall_per_robot_s = 1.5;
  // For a robot behind a driver: waits (at most reconnect_wait_s, or until stopped) for a lost
  // driver to come back; OK once it has.
  std::function<Status(std::stop_token)> await_driver;
  double reconnect_wait_s = 0;
  // Wall seconds between the pose reports of a driving robot (POSE events); 0: none.
  double pose_update_s = 0.5;
  // Its camera in 3D (mount, pitch range, fields of view), for looking at each level of
  // furniture with levels; unknown: every location is looked at as one surface.
  std::optional<maps::CameraModel> camera;
  // Its own pace where its configuration (or its simulator) gives it, else the request's: its
  // speeds for its travel times and search durations, its detector's model for the belief
  // after its looks. A search on several robots splits the home by each one's.
  OwnPace pace;
};

// What a search asks of the home it runs in (the server's is its database and robot registry).
class Home {
 public:
  virtual ~Home() = default;
  // The world of a request that ValidatePlanRequest accepted, loaded once, at the first plan.
  [[nodiscard]] virtual Result<World> LoadWorld(const PlanRequest& request) = 0;
  // Keeps the photo of an accepted detection, before the event that names it: its id.
  [[nodiscard]] virtual Result<std::string> KeepPhoto(const std::string& search_id,
                                                      const std::string& object,
                                                      const std::string& jpeg,
                                                      double taken_at_s) = 0;
  // The robot is free for the next search; called before the final state is announced.
  virtual void ReleaseRobot(const std::string& robot_id) = 0;
};

// What a run borrows from whoever starts it.
struct RunContext {
  Home& home;
  CostmapCache& costmaps;
  EventSink& events;
  const Clock& calendar;  // dates the memory of objects
};

class Crew;

class SearchRun {
 public:
  // `interrupted`: set when the stop is a shutdown (the search ends INTERRUPTED, not CANCELLED).
  SearchRun(RunContext ctx, std::string id, StartRequest request, SearchRobot robot,
            std::stop_token stop, const std::atomic<bool>& interrupted);
  // A search on several robots at once (request.robots, in the same order), each on its own
  // thread: they share the belief and split the locations between them (search/src/crew.hpp).
  SearchRun(RunContext ctx, std::string id, StartRequest request, std::vector<SearchRobot> robots,
            std::stop_token stop, const std::atomic<bool>& interrupted);
  ~SearchRun();
  SearchRun(const SearchRun&) = delete;
  SearchRun& operator=(const SearchRun&) = delete;

  // Runs the search to its end; its final state is stored, unless the server stops first.
  void Execute();

 private:
  class Loop;
  std::string id_;
  std::unique_ptr<Crew> crew_;  // several robots only
  std::vector<std::unique_ptr<Loop>> loops_;
};

}  // namespace seekd::search
