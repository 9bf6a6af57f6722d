#pragma once
// Does learning where things are pay? On generated homes each target object has
// habits: a few favourite places with fixed probabilities, and now and then somewhere new. Each
// day the robot searches for it from its dock; once found, it moves again. Four planners order
// the same searches (the same true places, the same detector rolls): the annotated categories
// with the expected-time planner, the learned priors (planner/learning.hpp) with it, the last
// place seen first then the annotated order, and an oracle that plans with the habit
// probabilities themselves. Halfway (by default) the habits change.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/planner/belief.hpp"
#include "seekd/planner/learning.hpp"

namespace seekd::experiments {

struct HabitStudyOptions {
  int homes = 100;
  int searches = 50;   // per object, one a day
  int change_at = 25;  // the habits change before this search (1-based; 0: never)
  std::uint64_t seed = 1;
  double speed_mps = 0.3;
  double new_place = 0.05;          // P(somewhere that is not a favourite) each day
  planner::DetectorModel detector;  // P(seen | there): the simulated detector and the learning's
  planner::LearningOptions learning;
  int max_locations = 14;  // homes with more planned locations are skipped (the exact planner)
};

enum HabitMethod { kAnnotated, kLearned, kLastSeenFirst, kOracle, kMethods };
const char* HabitMethodName(int method);

struct HabitStudy {
  // Time to find (s) per method, per search (index 0 = search 1), per object followed.
  std::array<std::vector<std::vector<double>>, kMethods> seconds;
  int homes = 0, objects = 0, skipped_homes = 0;
  // The mean time to find per method and search index.
  std::vector<double> Mean(int method) const;
};

[[nodiscard]] Result<HabitStudy> RunHabitStudy(const HabitStudyOptions& options);

std::string HabitStudyCsv(const HabitStudy& study);
// The table of means (windows of searches), the targets' check and the recovery after the
// change; writes the plot to `plot_path` when it is not empty (then names it).
std::string HabitStudyReport(const HabitStudy& study, const HabitStudyOptions& options,
                             const std::string& plot_path);

}  // namespace seekd::experiments
