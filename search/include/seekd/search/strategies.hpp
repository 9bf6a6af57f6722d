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

#include "seekd/core/pose.hpp"
#include "seekd/hw/detector.hpp"
#include "seekd/hw/robot_adapter.hpp"
#include "seekd/maps/costmap.hpp"
#include "seekd/maps/polygon.hpp"
#include "seekd/maps/visibility.hpp"
#include "seekd/planner/strategy.hpp"

namespace seekd::search {

using planner::Strategy;
using planner::StrategyOptions;

// What the strategy tells the executor as it goes.
struct StrategyEvent {
  enum class Kind {
    kLooked,           // a detection attempt; detections may be empty
    kPointReached,     // a pre-computed point was reached
    kPointSkipped,     // a pre-computed point could not be reached
    kObstructed,       // step-by-step met an obstruction
    kReturnedToStart,  // step-by-step went back to the location's start point
    kNote,             // a remark for the event log
  };
  Kind kind = Kind::kLooked;
  Pose2D pose;
  std::vector<hw::Detection> detections;
  std::string message;
  // kLooked at furniture with levels: the camera's pitch, and each level's share seen so far.
  std::optional<double> pitch_rad{};
  std::vector<double> level_shares{};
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
  std::function<Status(const Pose2D& goal, const Status& failure)> recover =
      [](const Pose2D&, const Status& failure) { return failure; };
  // Furniture with levels and a robot whose camera is known: each stop looks at every level not
  // yet seen enough (coverage->levels()), and what each look saw is added up in `coverage`.
  // Null: one look per stop.
  const maps::CameraModel* camera = nullptr;
  maps::LevelCoverage* coverage = nullptr;
  // The order a stop looks at the levels in (indices into coverage->levels()), e.g. the most
  // likely to hold a target first; empty: the highest first.
  std::vector<std::size_t> level_order{};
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

// True when the costmap shows a straight drive of `distance_m` from `from` (along its heading)
// blocked: it would put the robot's centre in a cell where the robot does not fit. A robot that
// already stands in such a cell (mis-localised, or close to the furniture) is held back only by
// obstacle cells themselves. A turn in place of a round robot sweeps no new cell.
bool CostmapBlocksDrive(const maps::Costmap& costmap, const Pose2D& from, double distance_m);

StrategyReport SearchStepByStep(StrategyContext& ctx, const StrategyOptions& options);
StrategyReport SearchPrecomputedPoints(StrategyContext& ctx, const StrategyOptions& options);
StrategyReport SearchLocation(Strategy strategy, StrategyContext& ctx,
                              const StrategyOptions& options);

}  // namespace seekd::search
