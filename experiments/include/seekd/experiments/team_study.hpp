#pragma once
// Several robots, one search, planned: on the homes study's generated homes (StudyHome), the
// planned expected time to find the targets with one, two and three robots. Robot 1 starts at
// the home's start, the others at seeded random free cells reachable from it; each robot drives
// at the same speed and searches at the same pace, travel along costmap paths. Every count of
// robots is planned by the team planner (planner/team.hpp): exact up to 10 locations, its
// heuristic beyond; one robot also by the single-robot planner, the better plan kept, so that
// the baseline is the best one-robot plan seekd makes.

#include <cstdint>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"

namespace seekd::experiments {

struct TeamStudyOptions {
  int homes = 50;  // per layout
  std::vector<std::string> layouts = {"small", "medium", "large"};
  std::uint64_t seed = 1;
  double speed_mps = 0.3;
  double budget_s = 0.05;  // the heuristic's
};

inline constexpr int kTeamStudyRobots = 3;

struct TeamStudyRow {
  std::string layout, home;
  int locations = 0;                         // with some probability and a reachable viewpoint
  double expected_s[kTeamStudyRobots] = {};  // sum_k E[T_k] with 1, 2, 3 robots
  double plan_ms[kTeamStudyRobots] = {};
  bool exact[kTeamStudyRobots] = {};
};

[[nodiscard]] Result<std::vector<TeamStudyRow>> RunTeamStudy(const TeamStudyOptions& options);

std::string TeamStudyCsv(const std::vector<TeamStudyRow>& rows);
// Per layout: mean expected time with 1, 2, 3 robots, the mean and median reduction against one
// robot, and the planning time.
std::string TeamStudyReport(const std::vector<TeamStudyRow>& rows, const TeamStudyOptions& options);

}  // namespace seekd::experiments
