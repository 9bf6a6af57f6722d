#include "seekd/experiments/team_study.hpp"

#include <chrono>
#include <limits>
#include <map>
#include <random>

#include "seekd/experiments/format.hpp"
#include "seekd/experiments/lab.hpp"
#include "seekd/experiments/planner_study.hpp"
#include "seekd/experiments/statistics.hpp"
#include "seekd/maps/costmap.hpp"
#include "seekd/planner/path_oracle.hpp"
#include "seekd/planner/team.hpp"

namespace seekd::experiments {
namespace {

constexpr int kExactMax = 10;  // the exact split up to this many locations (under 1 ms)

}  // namespace

std::vector<Eigen::Vector2d> TeamStarts(const GeneratedHome& home, const maps::Costmap& costmap,
                                        std::uint64_t seed) {
  std::vector<Eigen::Vector2d> starts = {home.start.head<2>()};
  const auto& components = costmap.Components();
  const auto component = components[costmap.Index(*costmap.CellAt(starts[0]))];
  std::vector<size_t> cells;
  for (size_t i = 0; i < components.size(); ++i)
    if (components[i] == component) cells.push_back(i);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, cells.size() - 1);
  while (starts.size() < kTeamStudyRobots)
    starts.push_back(costmap.Centre(costmap.CellOf(cells[pick(rng)])));
  return starts;
}

namespace {

// What one robot's EXPECTED_TIME search plans (exact up to 16 locations, else the heuristic).
planner::TimedOrder SingleRobotPlan(const planner::TimeInstance& instance,
                                    const TeamStudyOptions& options) {
  planner::ExpectedTimeOptions single;
  single.heuristic.budget_s = options.budget_s;
  return planner::SolveTimeInstance(instance, single);
}

// The team planner's plan: exact up to kExactMax locations, else the heuristic.
planner::TeamPlan SolveTeam(const planner::TeamInstance& team, const TeamStudyOptions& options) {
  auto exact = planner::ExactTeamPlan(team, kExactMax);
  if (exact.ok()) return std::move(*exact);
  planner::HeuristicOptions heuristic;
  heuristic.budget_s = options.budget_s;
  return planner::HeuristicTeamPlan(team, heuristic);
}

// The team of the first `robots` robots, planned; the plan's objective and time.
void PlanTeam(planner::TeamInstance team, int robots, const TeamStudyOptions& options,
              TeamStudyRow& row) {
  team.robots.resize(static_cast<size_t>(robots));
  const auto t0 = std::chrono::steady_clock::now();
  planner::TeamPlan plan = SolveTeam(team, options);
  if (robots == 1) {  // the baseline is the best one-robot plan seekd makes
    const auto single = SingleRobotPlan(team.ForRobot(0), options);
    if (single.objective < plan.objective)
      plan = {{single.order}, single.objective, single.optimal};
  }
  const auto t1 = std::chrono::steady_clock::now();
  row.expected_s[robots - 1] = plan.objective;
  row.plan_ms[robots - 1] = std::chrono::duration<double, std::milli>(t1 - t0).count();
  row.exact[robots - 1] = plan.optimal;
}

// Robots 1 and 2 of `team` (both at the study's speed), robot 2 made slower: the split at each
// one's speed against the split as if both were at robot 1's, on the true speeds.
void SlowerPartner(const GeneratedHome& home, const maps::Costmap& costmap, std::uint64_t seed,
                   const planner::TeamInstance& team, const Eigen::Vector2d& start,
                   const TeamStudyOptions& options, TeamStudyRow& row) {
  const double slow_mps = options.speed_mps * options.slow_factor;
  std::vector<std::vector<PriorCategory>> categories;
  const auto slow_inputs = StudyInputs(home, costmap, seed, slow_mps, categories);
  planner::PathOracle oracle(costmap);
  planner::TeamInstance unpaced = team;
  unpaced.robots.resize(2);
  planner::TeamInstance paced = unpaced;
  paced.robots[1] = planner::RobotTimesFrom(slow_inputs, start, slow_mps, oracle);
  row.paced_s = SolveTeam(paced, options).objective;
  row.unpaced_s = planner::TeamObjective(paced, SolveTeam(unpaced, options).orders);
}

Result<TeamStudyRow> StudyRow(const std::string& layout, int index,
                              const TeamStudyOptions& options) {
  SEEKD_ASSIGN_OR_RETURN(auto home, StudyHome(layout, index, options.seed));
  const maps::Costmap costmap(home.grid);
  std::vector<std::vector<PriorCategory>> categories;
  const std::uint64_t seed = options.seed * 1000003 + static_cast<std::uint64_t>(index);
  const auto inputs = StudyInputs(home, costmap, seed, options.speed_mps, categories);
  planner::PathOracle oracle(costmap);
  planner::TeamInstance team;
  for (const auto& in : inputs) {
    double p = 0;
    for (double q : in.target_probabilities) p += q;
    team.probability.push_back(p);
  }
  const auto starts = TeamStarts(home, costmap, seed);
  for (const auto& start : starts)
    team.robots.push_back(planner::RobotTimesFrom(inputs, start, options.speed_mps, oracle));
  TeamStudyRow row;
  row.layout = layout;
  row.home = home.name;
  for (size_t i = 0; i < inputs.size(); ++i)
    row.locations += team.probability[i] > 0 && std::isfinite(team.robots[0].travel_s[i + 1]);
  for (int robots = 1; robots <= kTeamStudyRobots; ++robots) PlanTeam(team, robots, options, row);
  SlowerPartner(home, costmap, seed, team, starts[1], options, row);
  return row;
}

}  // namespace

Result<std::vector<TeamStudyRow>> RunTeamStudy(const TeamStudyOptions& options) {
  if (options.homes < 1) return Status::InvalidArgument("homes must be at least 1");
  std::vector<TeamStudyRow> rows;
  for (const auto& layout : options.layouts) {
    for (int i = 0; i < options.homes; ++i) {
      SEEKD_ASSIGN_OR_RETURN(auto row, StudyRow(layout, i, options));
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

std::string TeamStudyCsv(const std::vector<TeamStudyRow>& rows) {
  std::string out =
      "layout,home,locations,expected_1_s,expected_2_s,expected_3_s,plan_1_ms,plan_2_ms,"
      "plan_3_ms,exact_1,exact_2,exact_3,paced_2_s,unpaced_2_s\n";
  for (const auto& r : rows) {
    out += r.layout + "," + r.home + "," + std::to_string(r.locations);
    for (double e : r.expected_s) out += "," + Fixed(e, 3);
    for (double t : r.plan_ms) out += "," + Fixed(t, 3);
    for (bool x : r.exact) out += x ? ",1" : ",0";
    out += "," + Fixed(r.paced_s, 3) + "," + Fixed(r.unpaced_s, 3) + "\n";
  }
  return out;
}

namespace {

// Two robots of different paces: the split at each one's speed against the split as if equal.
std::string PacesReport(std::map<std::string, std::vector<const TeamStudyRow*>>& by_layout,
                        const TeamStudyOptions& options) {
  std::string out =
      "\n## Two robots of different paces\n\nRobots 1 and 2 as above, robot 2 at " +
      Fixed(options.slow_factor * options.speed_mps, 2) +
      " m/s (its travel and its search durations). The split at each robot's own speed (what "
      "seekd plans with the robots' configured speeds) against the split as if robot 2 drove at "
      "robot 1's speed, both plans' expected times taken at the true speeds. Less = 1 - (each "
      "one's speed) / (as if equal), per home.\n\n"
      "| layout | homes | each one's speed (s) | as if equal (s) | less: mean / median / max |\n"
      "| --- | --- | --- | --- | --- |\n";
  for (const auto& layout : options.layouts) {
    std::vector<double> paced, unpaced, less;
    for (const auto* r : by_layout[layout]) {
      paced.push_back(r->paced_s);
      unpaced.push_back(r->unpaced_s);
      less.push_back(100 * (1 - r->paced_s / r->unpaced_s));
    }
    const auto s = Summarise(less);
    out += "| " + layout + " | " + std::to_string(paced.size()) + " | " +
           Fixed(Summarise(paced).mean, 1) + " | " + Fixed(Summarise(unpaced).mean, 1) + " | " +
           Fixed(s.mean, 1) + " % / " + Fixed(s.median, 1) + " % / " + Fixed(s.max, 1) + " % |\n";
  }
  return out;
}

}  // namespace

std::string TeamStudyReport(const std::vector<TeamStudyRow>& rows,
                            const TeamStudyOptions& options) {
  std::string out =
      "# Several robots, one search: the planned expected time to find\n\n"
      "`seekd-lab --team-study " +
      std::to_string(options.homes) + " --seed " + std::to_string(options.seed) +
      "`: the homes study's generated homes; robot 1 at the home's start, robots 2 and 3 at "
      "seeded random free cells reachable from it, all at " +
      Fixed(options.speed_mps, 1) +
      " m/s with the same step-by-step search durations. Expected time = sum over the targets "
      "of E[T_k] in the plan (the team planner: exact up to 10 locations, its heuristic "
      "beyond). Reduction = 1 - (expected time with k robots) / (with one), per home.\n\n"
      "| layout | homes | locations (mean) | 1 robot (s) | 2 robots (s) | 3 robots (s) | "
      "2 robots: reduction mean / median | 3 robots: reduction mean / median | planned "
      "exactly | plan, 3 robots (median / max ms) |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  std::map<std::string, std::vector<const TeamStudyRow*>> by_layout;
  for (const auto& r : rows) by_layout[r.layout].push_back(&r);
  for (const auto& layout : options.layouts) {
    const auto& group = by_layout[layout];
    std::vector<double> loc, e[kTeamStudyRobots], cut2, cut3, ms3;
    int exact = 0;
    for (const auto* r : group) {
      loc.push_back(r->locations);
      for (int k = 0; k < kTeamStudyRobots; ++k) e[k].push_back(r->expected_s[k]);
      cut2.push_back(100 * (1 - r->expected_s[1] / r->expected_s[0]));
      cut3.push_back(100 * (1 - r->expected_s[2] / r->expected_s[0]));
      ms3.push_back(r->plan_ms[2]);
      exact += r->exact[2];
    }
    const auto s2 = Summarise(cut2), s3 = Summarise(cut3), t3 = Summarise(ms3);
    out += "| " + layout + " | " + std::to_string(group.size()) + " | " +
           Fixed(Summarise(loc).mean, 1) + " | " + Fixed(Summarise(e[0]).mean, 1) + " | " +
           Fixed(Summarise(e[1]).mean, 1) + " | " + Fixed(Summarise(e[2]).mean, 1) + " | " +
           Fixed(s2.mean, 1) + " % / " + Fixed(s2.median, 1) + " % | " + Fixed(s3.mean, 1) +
           " % / " + Fixed(s3.median, 1) + " % | " + std::to_string(exact) + " | " +
           Fixed(t3.median, 1) + " / " + Fixed(t3.max, 1) + " |\n";
  }
  return out + PacesReport(by_layout, options);
}

}  // namespace seekd::experiments
