#pragma once
// Does searching level by level find what lies on shelves? On generated homes the shelves and
// cabinets (0.3 to 0.6 m deep) become shelving units with three levels (a low shelf, a middle one
// and a top) and each target is put on one level of one of them. The same robot (a camera on a head
// that tilts) searches each home twice with the same seed: once as seekd searched before levels
// existed (one look per stop at the head's resting pitch, a location searched when its strategy
// ends) and once level by level (docs/planner.md). The simulator sees an object on a level only
// where the camera model says it can, in both.

#include <cstdint>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"

namespace seekd::experiments {

struct ShelfStudyOptions {
  int homes = 30;
  std::string layout = "medium";
  std::uint64_t seed = 1;
  int shelving_units = 3;  // per home (at most its pieces)
  // The levels' heights, drawn per unit: low, middle and top.
  double low_min_m = 0.1, low_max_m = 0.3;
  double middle_min_m = 0.6, middle_max_m = 0.9;
  double top_min_m = 1.1, top_max_m = 1.3;
  double camera_height_m = 1.5;
  double pitch_min_rad = 0.0, pitch_max_rad = 1.0;  // the head; it rests at 0.35 rad
  bool noise = false;  // the detector's misses and false alarms (off: what the camera can see)
};

// One target of one search.
struct ShelfFind {
  int home = 0;
  std::string variant;  // "flat" or "levels"
  std::string object;
  std::string level;  // "low", "middle", "top"
  bool found = false;
};

// One search.
struct ShelfSearch {
  int home = 0;
  std::string variant;
  std::string state;
  double robot_s = 0;  // the search's duration, robot time
  double wall_ms = 0;  // seekd's wall time for the whole search (planning, geometry, simulator)
  double plan_ms = 0;  // the planner's wall time for a plan of the search (PlanSearch)
  int looks = 0;
};

struct ShelfStudy {
  std::vector<ShelfFind> finds;
  std::vector<ShelfSearch> searches;
  int skipped_homes = 0;  // without a shelf or a cabinet
};

[[nodiscard]] Result<ShelfStudy> RunShelfStudy(const ShelfStudyOptions& options);

std::string ShelfStudyCsv(const ShelfStudy& study);
// The share found per variant and level, the time each variant took, the verdict.
std::string ShelfStudyReport(const ShelfStudy& study, const ShelfStudyOptions& options);

}  // namespace seekd::experiments
