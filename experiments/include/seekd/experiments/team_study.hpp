#pragma once
// Several robots, one search, planned: on the homes study's generated homes (StudyHome), the
// planned expected time to find the targets with one, two and three robots. Robot 1 starts at
// the home's start, the others at seeded random free cells reachable from it; each robot drives
// at the same speed and searches at the same pace, travel along costmap paths. Every count of
// robots is planned by the team planner (planner/team.hpp): exact up to 10 locations, its
// heuristic beyond; one robot also by the single-robot planner, the better plan kept, so that
// the baseline is the best one-robot plan seekd makes. Robots of different paces: robots 1 and 2
// with robot 2 at `slow_factor` of the linear speed (its travel and its search durations), split at
// each one's speed or as if both drove at robot 1's, each plan's expected time taken at the true
// speeds.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/experiments/home_generator.hpp"
#include "seekd/maps/costmap.hpp"

namespace seekd::experiments {

struct TeamStudyOptions {
  int homes = 50;  // per layout
  std::vector<std::string> layouts = {"small", "medium", "large"};
  std::uint64_t seed = 1;
  double speed_mps = 0.3;
  double budget_s = 0.05;    // the heuristic's
  double slow_factor = 0.5;  // robot 2's speed, of robot 1's, for the two paces
};

inline constexpr int kTeamStudyRobots = 3;

struct TeamStudyRow {
  std::string layout, home;
  int locations = 0;                         // with some probability and a reachable viewpoint
  double expected_s[kTeamStudyRobots] = {};  // sum_k E[T_k] with 1, 2, 3 robots
  double plan_ms[kTeamStudyRobots] = {};
  bool exact[kTeamStudyRobots] = {};
  // Robots 1 and 2, robot 2 slower: sum_k E[T_k] of the split at each one's speed, and of the
  // split as if both were at robot 1's (both at the true speeds).
  double paced_s = 0, unpaced_s = 0;
};

[[nodiscard]] Result<std::vector<TeamStudyRow>> RunTeamStudy(const TeamStudyOptions& options);

// Where the robots of a home's team start: robot 1 at the home's start, the others at seeded
// random free cells of its component (kTeamStudyRobots in all).
std::vector<Eigen::Vector2d> TeamStarts(const GeneratedHome& home, const maps::Costmap& costmap,
                                        std::uint64_t seed);

// The same homes and starts searched for real: seekd's executor in process, one search on 1, 2
// and 3 simulated robots (noise off, paced at `time_scale` so that the robots' clocks keep
// together), EXPECTED_TIME, ending once every target is found. The time to find a target is the
// robot time of the first detection that counts it.
struct TeamSimulationOptions {
  int homes = 10;  // per layout
  std::vector<std::string> layouts = {"small", "medium", "large"};
  std::uint64_t seed = 1;
  double time_scale = 100;
};

struct TeamSimulationRow {
  std::string layout, home, state;
  int robots = 1;
  std::vector<std::string> targets;
  std::map<std::string, double> found_s;  // target -> robot time of its first counted detection
  double robot_s = 0;                     // the search's robot time
};

[[nodiscard]] Result<std::vector<TeamSimulationRow>> RunTeamSimulation(
    const TeamSimulationOptions& options);
std::string TeamSimulationCsv(const std::vector<TeamSimulationRow>& rows);
// Per layout and count of robots: the share found, and over the targets every count of robots
// found, the mean time to find and its reduction against one robot.
std::string TeamSimulationReport(const std::vector<TeamSimulationRow>& rows,
                                 const TeamSimulationOptions& options);

std::string TeamStudyCsv(const std::vector<TeamStudyRow>& rows);
// Per layout: mean expected time with 1, 2, 3 robots, the mean and median reduction against one
// robot, and the planning time.
std::string TeamStudyReport(const std::vector<TeamStudyRow>& rows, const TeamStudyOptions& options);

}  // namespace seekd::experiments
