#pragma once
// Expected-time plans for several robots searching one home at once.
//
// Each robot r has its own start, travel times and search durations; the locations are split
// between the robots and each robot searches its share in its own order, all starting at
// once. A target is found when the robot that has its location finishes searching it, so with
// C_i the time at which location i's search ends on its robot's route, the objective is again
//   sum_k E[T_k] = sum_i P_i C_i,
// a sum over the robots of each one's own single-robot objective on its share. Exact for small
// homes: for each robot, the best order of every subset of the locations (the single-robot
// programme on that subset), then the best split by a programme over the robots and subsets,
// O(R 3^n) on top. Larger homes: insertion by the marginal expected time (each location, most
// probable first, where it adds the least), then local search (moving a location to another
// robot or place, swapping two between robots, re-ordering each share), anytime within a budget.

#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/planner/expected_time.hpp"

namespace seekd::planner {

// One robot's times: index 0 of `travel_s` is its start, i + 1 location i.
struct RobotTimes {
  std::vector<double> search_s;  // s_i on this robot
  std::vector<double> travel_s;  // (n + 1) x (n + 1), row-major; +inf when unreachable
};

struct TeamInstance {
  std::vector<double> probability;  // P_i, summed over the targets
  std::vector<RobotTimes> robots;
  size_t size() const { return probability.size(); }
  TimeInstance ForRobot(size_t r) const;  // the single-robot instance of robot r
};

struct TeamPlan {
  std::vector<std::vector<size_t>> orders;  // per robot, location indices in visiting order
  double objective = 0;                     // sum_i P_i C_i, each C_i on its robot's route
  bool optimal = false;                     // proven optimal (exact programme)
};

// One robot's times over every input location, from `start` (+inf where it has no viewpoint
// that `distance` reaches): each location is represented by its candidate nearest the start.
RobotTimes RobotTimesFrom(const std::vector<ExpectedTimeInput>& inputs,
                          const Eigen::Vector2d& start, double speed_mps, DistanceOracle& distance);

// sum_i P_i C_i of the robots' orders.
double TeamObjective(const TeamInstance& instance, const std::vector<std::vector<size_t>>& orders);

// The exact optimum over every split and order of the locations with P_i > 0 that some robot
// can reach (the others are left out). INVALID_ARGUMENT above `max_n` such locations or
// without robots.
[[nodiscard]] Result<TeamPlan> ExactTeamPlan(const TeamInstance& instance, int max_n = 12);

// Marginal-time insertion, then local search within options.budget_s.
TeamPlan HeuristicTeamPlan(const TeamInstance& instance, const HeuristicOptions& options = {});

}  // namespace seekd::planner
