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
  row.targets = request.plan.targets;
  for (const auto& e : events) {
    for (const auto& d : e.detections()) {
      if (!d.accepted()) continue;
      auto [it, fresh] = row.found_s.try_emplace(d.object(), e.elapsed_s());
      if (!fresh) it->second = std::min(it->second, e.elapsed_s());
    }
    if (e.kind() == v1::SearchEvent::FINISHED) row.robot_s = e.elapsed_s();
  }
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
  std::string out = "layout,home,robots,state,robot_s,target,found,find_s\n";
  for (const auto& r : rows) {
    for (const auto& target : r.targets) {
      const auto it = r.found_s.find(target);
      out += fmt::format("{},{},{},{},{:.1f},{},{},{}\n", r.layout, r.home, r.robots, r.state,
                         r.robot_s, target, it != r.found_s.end() ? 1 : 0,
                         it != r.found_s.end() ? fmt::format("{:.1f}", it->second) : "");
    }
  }
  return out;
}

namespace {

// One layout's lines of the report: with k robots, the targets found, and over the targets that
// every count of robots found, the mean time to find.
std::string LayoutLines(const std::vector<TeamSimulationRow>& rows, const std::string& layout) {
  // (home, target) -> the time to find with 1, 2, 3 robots (negative: not found)
  std::map<std::pair<std::string, std::string>, std::vector<double>> times;
  int found[kTeamStudyRobots] = {}, targets = 0, homes = 0;
  for (const auto& r : rows) {
    if (r.layout != layout) continue;
    homes += r.robots == 1;
    targets += r.robots == 1 ? static_cast<int>(r.targets.size()) : 0;
    found[r.robots - 1] += static_cast<int>(r.found_s.size());
    for (const auto& target : r.targets) {
      auto& t = times[{r.home, target}];
      t.resize(kTeamStudyRobots, -1);
      if (auto it = r.found_s.find(target); it != r.found_s.end()) t[r.robots - 1] = it->second;
    }
  }
  std::vector<double> by[kTeamStudyRobots], cut[kTeamStudyRobots];
  for (const auto& [pair, t] : times) {
    if (*std::min_element(t.begin(), t.end()) < 0) continue;  // not found by every count
    for (int k = 0; k < kTeamStudyRobots; ++k) {
      by[k].push_back(t[k]);
      if (t[0] > 0) cut[k].push_back(100 * (1 - t[k] / t[0]));
    }
  }
  std::string out;
  const double alone = Summarise(by[0]).mean;
  for (int k = 0; k < kTeamStudyRobots; ++k) {
    const double mean = Summarise(by[k]).mean;
    out += fmt::format("| {} | {} | {} | {} of {} | {} | {:.1f} | {} |\n", layout, homes, k + 1,
                       found[k], targets, by[k].size(), mean,
                       k == 0 ? "-"
                              : fmt::format("{:.1f} % / {:.1f} %", 100 * (1 - mean / alone),
                                            Summarise(cut[k]).median));
  }
  return out;
}

}  // namespace

std::string TeamSimulationReport(const std::vector<TeamSimulationRow>& rows,
                                 const TeamSimulationOptions& options) {
  std::string out = fmt::format(
      "# Several robots, one search: the simulated time to find\n\n"
      "`seekd-lab --team-simulate {} --seed {}`: the team study's homes and starts, each "
      "searched by seekd's executor on 1, 2 and 3 simulated robots (noise off, {}x real time), "
      "EXPECTED_TIME on the annotated priors, ending once every target is found. Time to find = "
      "the robot time of the first detection that counts the target. The times compare the "
      "targets that every count of robots found (a target none found is the simulated camera "
      "missing it from the viewpoints searched); less = 1 - (mean with k robots) / (mean with "
      "one), and the median of that per target.\n\n"
      "| layout | homes | robots | found | compared | time to find (mean s) | less: of the mean "
      "/ median per target |\n| --- | --- | --- | --- | --- | --- | --- |\n",
      options.homes, options.seed, options.time_scale);
  for (const auto& layout : options.layouts) out += LayoutLines(rows, layout);
  return out;
}

}  // namespace seekd::experiments
