// The team study's homes searched for real, on 1, 2 and 3 simulated robots.
#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "seekd/experiments/format.hpp"
#include "seekd/experiments/in_process.hpp"
#include "seekd/experiments/lab.hpp"
#include "seekd/experiments/statistics.hpp"
#include "seekd/experiments/team_study.hpp"

namespace seekd::experiments {
namespace {

std::string RobotId(int r) { return "robot-" + std::to_string(r + 1); }

server::RobotConfig TeamRobot(const GeneratedHome& home, int r, const Eigen::Vector2d& start,
                              const TeamSimulationOptions& o, std::uint64_t seed) {
  server::RobotConfig robot;
  robot.id = RobotId(r);
  robot.adapter = "sim";
  robot.sim.noise = false;
  robot.sim.seed = seed + static_cast<std::uint64_t>(r);
  robot.sim.time_scale = o.time_scale;
  robot.start = Pose2D{start.x(), start.y(), 0};
  for (const auto& placed : home.truth) robot.objects.push_back({placed.object, placed.xy});
  return robot;
}

// The first `robots` robots, each placed at its start; the annotated priors, so that what an
// earlier search of the same home found does not help the next.
server::StartRequest TeamRequest(const GeneratedHome& home, const std::string& map_id,
                                 const std::vector<Eigen::Vector2d>& starts, int robots,
                                 std::uint64_t seed) {
  server::StartRequest start;
  start.plan.map = map_id;
  start.plan.targets = home.targets;
  start.plan.cost = planner::CostFunction::kExpectedTime;
  start.plan.priors = search::PriorSource::kAnnotated;
  start.plan.seed = seed;
  start.stop_when_found = true;
  for (int r = 0; r < robots; ++r) {
    start.robots.push_back(RobotId(r));
    start.starts.push_back({starts[r].x(), starts[r].y(), 0});
  }
  if (robots == 1) {
    start.robot = start.robots[0];
    start.has_start = true;
    start.plan.start = starts[0];
    start.robots.clear();
    start.starts.clear();
  }
  return start;
}

// The row of one search: its outcome and when each target was first counted as found.
Result<TeamSimulationRow> SearchOnce(InProcessSeekd& lab, const server::StartRequest& request) {
  SEEKD_ASSIGN_OR_RETURN(const auto search, lab.executor.Start(request));
  storage::SearchRepository searches(*lab.db);
  SEEKD_ASSIGN_OR_RETURN(const auto record, AwaitEnd(searches, search.id));
  SEEKD_ASSIGN_OR_RETURN(const auto events, lab.log.After(search.id, 0, 1000000));
  TeamSimulationRow row;
  row.state = std::string(storage::ToString(record.state));
  row.targets = static_cast<int>(request.plan.targets.size());
  std::map<std::string, double> found_at;
  for (const auto& e : events) {
    for (const auto& d : e.detections()) {
      if (!d.accepted()) continue;
      auto [it, fresh] = found_at.try_emplace(d.object(), e.elapsed_s());
      if (!fresh) it->second = std::min(it->second, e.elapsed_s());
    }
    if (e.kind() == v1::SearchEvent::FINISHED) row.robot_s = e.elapsed_s();
  }
  row.found = static_cast<int>(found_at.size());
  for (const auto& [object, t] : found_at) row.find_s += t / row.found;
  return row;
}

Status SimulateHome(const std::string& layout, int index, const TeamSimulationOptions& o,
                    std::vector<TeamSimulationRow>& rows) {
  SEEKD_ASSIGN_OR_RETURN(const auto home, StudyHome(layout, index, o.seed));
  const std::uint64_t seed = o.seed * 1000003 + static_cast<std::uint64_t>(index);
  const auto starts = TeamStarts(home, maps::Costmap(home.grid), seed);
  SEEKD_ASSIGN_OR_RETURN(auto db, storage::Database::Open(":memory:", storage::SeekdMigrations()));
  storage::NewMap new_map{"home", home.yaml_text, home.image, home.yaml, home.grid};
  SEEKD_ASSIGN_OR_RETURN(auto map, storage::MapRepository(*db).Create(new_map));
  SEEKD_RETURN_IF_ERROR(
      storage::LocationRepository(*db).Import(map.id, home.locations, false).status());
  InProcessSeekd lab(std::move(db));
  for (int r = 0; r < kTeamStudyRobots; ++r) {
    SEEKD_RETURN_IF_ERROR(lab.robots.AddConfigured(TeamRobot(home, r, starts[r], o, seed)));
  }
  for (int robots = 1; robots <= kTeamStudyRobots; ++robots) {
    auto row = SearchOnce(lab, TeamRequest(home, map.id, starts, robots, seed));
    if (!row.ok()) return row.status().WithPrefix(home.name);
    row->layout = layout;
    row->home = home.name;
    row->robots = robots;
    rows.push_back(std::move(*row));
  }
  return Status::Ok();
}

}  // namespace

Result<std::vector<TeamSimulationRow>> RunTeamSimulation(const TeamSimulationOptions& options) {
  if (options.homes < 1) return Status::InvalidArgument("homes must be at least 1");
  if (!(options.time_scale > 0)) {
    return Status::InvalidArgument(
        "time_scale must be above 0: the robots' clocks keep together "
        "only when paced");
  }
  std::vector<TeamSimulationRow> rows;
  for (const auto& layout : options.layouts) {
    for (int i = 0; i < options.homes; ++i) {
      SEEKD_RETURN_IF_ERROR(SimulateHome(layout, i, options, rows));
    }
  }
  return rows;
}

std::string TeamSimulationCsv(const std::vector<TeamSimulationRow>& rows) {
  std::string out = "layout,home,robots,state,targets,found,find_s,robot_s\n";
  for (const auto& r : rows) {
    out += fmt::format("{},{},{},{},{},{},{:.1f},{:.1f}\n", r.layout, r.home, r.robots, r.state,
                       r.targets, r.found, r.find_s, r.robot_s);
  }
  return out;
}

std::string TeamSimulationReport(const std::vector<TeamSimulationRow>& rows,
                                 const TeamSimulationOptions& options) {
  std::string out = fmt::format(
      "# Several robots, one search: the simulated time to find\n\n"
      "`seekd-lab --team-simulate {} --seed {}`: the team study's homes and starts, each "
      "searched by seekd's executor on 1, 2 and 3 simulated robots (noise off, {}x real time), "
      "EXPECTED_TIME on the annotated priors, ending once every target is found. Time to find = "
      "the robot time of the first detection that counts the target, averaged over the targets "
      "found; reduction = 1 - (with k robots) / (with one), per home, then the mean.\n\n"
      "| layout | homes | robots | time to find (mean s) | reduction (mean / median) | found | "
      "search's robot time (mean s) |\n| --- | --- | --- | --- | --- | --- | --- |\n",
      options.homes, options.seed, options.time_scale);
  std::map<std::pair<std::string, std::string>, double> alone;  // (layout, home) -> 1 robot
  for (const auto& r : rows)
    if (r.robots == 1) alone[{r.layout, r.home}] = r.find_s;
  for (const auto& layout : options.layouts) {
    for (int robots = 1; robots <= kTeamStudyRobots; ++robots) {
      std::vector<double> find, cut, robot_s;
      int found = 0, targets = 0, homes = 0;
      for (const auto& r : rows) {
        if (r.layout != layout || r.robots != robots) continue;
        ++homes;
        find.push_back(r.find_s);
        robot_s.push_back(r.robot_s);
        found += r.found;
        targets += r.targets;
        const double one = alone[{r.layout, r.home}];
        if (one > 0) cut.push_back(100 * (1 - r.find_s / one));
      }
      if (homes == 0) continue;
      const auto c = Summarise(cut);
      out += fmt::format("| {} | {} | {} | {:.1f} | {} | {} of {} | {:.1f} |\n", layout, homes,
                         robots, Summarise(find).mean,
                         robots == 1 ? "-" : fmt::format("{:.1f} % / {:.1f} %", c.mean, c.median),
                         found, targets, Summarise(robot_s).mean);
    }
  }
  return out;
}

}  // namespace seekd::experiments
