#pragma once
// The paper's two ways of searching one location once the robot has reached it (section 2.5),
// as the planner knows them: their names, their parameters and how long each is expected to
// take. The search engine's strategies (search/strategies.hpp) carry them out.

#include <cmath>
#include <optional>
#include <string_view>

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
  // Furniture with levels (shelves), with a robot whose camera model is known: at each stop
  // the camera looks at every level not yet seen enough, tilted for it, and the location counts
  // as searched once each level's seen share reaches level_seen_share. Off: one look per stop,
  // as on flat furniture (the flat behaviour, for comparison).
  bool look_at_levels = true;
  double level_seen_share = 0.9;
};

// How long searching a location is expected to take, s, for the expected-time planner:
// step-by-step walks a loop around the polygon at the approach distance (perimeter + 2 pi d),
// stopping every step_m (at least min_stops_for_lap, at most max_stops times) to turn and
// detect; pre-computed points makes its stops on a loop through the middle of the band;
// visit-only takes no time. `speed_mps` and `angular_rps` are the robot's. With `levels` > 1
// (and look_at_levels) each stop looks once per level.
double EstimateSearchSeconds(Strategy strategy, const StrategyOptions& options,
                             const maps::Polygon& polygon, double speed_mps,
                             double angular_rps = 0.8, int levels = 1);

}  // namespace seekd::planner
