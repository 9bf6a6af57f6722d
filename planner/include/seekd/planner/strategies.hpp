#pragma once
// The paper's two ways of searching one location once the robot has reached it (section 2.5):
// step-by-step around the furniture, and a tour of pre-computed points. Both drive the robot
// through the adapter interfaces only; they have no threads and no clock of their own.

#include <functional>
#include <optional>
#include <random>
#include <stop_token>
#include <string>
#include <vector>

#include "seekd/hw/detector.hpp"
#include "seekd/hw/robot_adapter.hpp"
#include "seekd/maps/costmap.hpp"
#include "seekd/maps/polygon.hpp"
#include "seekd/maps/viewpoints.hpp"

namespace seekd::planner {

// kVisitOnly does not search at all: it is the paper's experiment 2, where the search of each
// location is skipped and only the navigation between locations is measured.
enum class Strategy { kStepByStep, kPrecomputedPoints, kVisitOnly };
std::string_view ToString(Strategy s);
std::optional<Strategy> ParseStrategy(std::string_view word);

// Every number is a parameter with the paper's value as default.
struct StrategyOptions {
  double approach_distance_m = 0.30;   // approach the surface to 30 cm
  double detect_timeout_s = 6.0;       // detect for up to 6 s
  double turn_rad = M_PI / 2;          // turn 90 degrees (right first, left after a return)
  double step_m = 1.0;                 // drive 100 cm
  double lap_radius_m = 2.0;           // a lap is done within 2 m of the start...
  int min_stops_for_lap = 4;           // ...after at least four stops
  int max_stops = 40;                  // safety bound, not in the paper
  int precomputed_points = 8;          // eight random points around the location
  maps::ViewpointOptions points_band;  // where those points may lie
};

// What the strategy tells the executor as it goes.
struct StrategyEvent {
  enum class Kind {
    kLooked,           // a detection attempt; detections may be empty
    kPointReached,     // a pre-computed point was reached
    kPointSkipped,     // a pre-computed point could not be reached
    kObstructed,       // step-by-step met an obstruction
    kReturnedToStart,  // step-by-step went back to the location's start point
  };
  Kind kind = Kind::kLooked;
  hw::Pose2D pose;
  std::vector<hw::Detection> detections;
  std::string message;
};

struct StrategyContext {
  std::string location_name;
  maps::Polygon polygon;
  std::vector<std::string> targets;  // objects looked for
  hw::RobotAdapter& robot;
  hw::Detector& detector;
  // For the pre-computed points, and checked before each of step-by-step's drives.
  const maps::Costmap& costmap;
  std::mt19937_64& rng;
  std::stop_token stop;
  // Wall-clock deadline for a robot call expected to take `expected_s` of robot time.
  std::function<hw::Deadline(double expected_s)> deadline;
  std::function<void(const StrategyEvent&)> emit;
  // True when the search may end the location early (stop_when_found and all found).
  std::function<bool()> done = [] { return false; };
  // The executor's recoveries for a navigation inside the location that failed (going back to
  // the start): returns how the navigation to `goal` ended after them.
  std::function<Status(const hw::Pose2D& goal, const Status& failure)> recover =
      [](const hw::Pose2D&, const Status& failure) { return failure; };
};

struct StrategyReport {
  int looks = 0;
  int points_skipped = 0;
  std::string ended_because;  // why the strategy finished, for the event log
  Status status;              // CANCELLED, or the adapter failure that ended it
  // The strategy could not go on (step-by-step could not get back to its start): part of the
  // location was not looked at; `ended_because` says why.
  bool partly = false;
};

// How long searching a location is expected to take, s, for the expected-time planner:
// step-by-step walks a loop around the polygon at the approach distance (perimeter + 2 pi d),
// stopping every step_m (at least min_stops_for_lap, at most max_stops times) to turn and
// detect; pre-computed points makes its stops on a loop through the middle of the band;
// visit-only takes no time. `speed_mps` and `angular_rps` are the robot's.
double EstimateSearchSeconds(Strategy strategy, const StrategyOptions& options,
                             const maps::Polygon& polygon, double speed_mps,
                             double angular_rps = 0.8);

// True when the costmap shows a straight drive of `distance_m` from `from` (along its heading)
// blocked: it would put the robot's centre in a cell where the robot does not fit. A robot that
// already stands in such a cell (mis-localised, or close to the furniture) is held back only by
// obstacle cells themselves. A turn in place of a round robot sweeps no new cell.
bool CostmapBlocksDrive(const maps::Costmap& costmap, const hw::Pose2D& from, double distance_m);

StrategyReport SearchStepByStep(StrategyContext& ctx, const StrategyOptions& options);
StrategyReport SearchPrecomputedPoints(StrategyContext& ctx, const StrategyOptions& options);
StrategyReport SearchLocation(Strategy strategy, StrategyContext& ctx,
                              const StrategyOptions& options);

}  // namespace seekd::planner
