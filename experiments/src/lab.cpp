#include "seekd/experiments/lab.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "seekd/server/executor.hpp"
#include "seekd/experiments/box_plot.hpp"
#include "seekd/experiments/statistics.hpp"
#include "seekd/maps/geojson.hpp"
#include "seekd/storage/repositories.hpp"

namespace seekd::experiments {
namespace {

using nlohmann::json;

Result<std::string> Read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound("cannot read '" + path.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The same seed for every variant of a (scenario, repetition): paired runs.
std::uint64_t RunSeed(std::uint64_t seed, size_t scenario, int repetition) {
  std::uint64_t h = 1469598103934665603ull ^ seed;
  for (std::uint64_t v :
       {static_cast<std::uint64_t>(scenario), static_cast<std::uint64_t>(repetition)}) {
    h = (h ^ v) * 1099511628211ull;
    h ^= h >> 29;
  }
  return h % 1000000007ull + 1;
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string P(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, p < 0.001 ? "%.1e" : "%.3f", p);
  return buf;
}

struct Scenario {
  std::string name;
  std::vector<std::string> targets;
  std::vector<hw::SimObject> truth;
  std::map<std::string, std::string> truth_location;  // object -> location name
  hw::Pose2D start;
  std::map<std::string, std::map<std::string, std::string>> priors_override;
};

}  // namespace

Result<LabResult> RunExperiment(const LabOptions& options) {
  auto text = Read(options.scenarios);
  if (!text.ok()) return text.status();
  const json file = json::parse(*text, nullptr, false);
  if (!file.is_object() || !file.contains("map") || !file.contains("annotations")) {
    return Status::InvalidArgument("'" + options.scenarios.string() + "' is not a scenario file");
  }
  LabResult result;
  result.experiment =
      file.contains("strategies") ? Experiment::kStrategies : Experiment::kCostFunctions;
  const json& variants =
      result.experiment == Experiment::kStrategies ? file["strategies"] : file["cost_functions"];
  for (const auto& v : variants) result.variants.push_back(v.get<std::string>());

  // The home: map and furniture into an in-memory database, as a client would import them.
  const auto dir = options.scenarios.parent_path();
  auto yaml_text = Read(dir / file["map"].get<std::string>());
  if (!yaml_text.ok()) return yaml_text.status();
  auto yaml = maps::ParseMapYaml(*yaml_text);
  if (!yaml.ok()) return yaml.status();
  std::string image_name = file["map"].get<std::string>();
  image_name = image_name.substr(0, image_name.rfind('.')) + ".pgm";
  auto image = Read(dir / image_name);
  if (!image.ok()) return image.status();
  auto grid = maps::DecodeMapImage(*yaml, *image);
  if (!grid.ok()) return grid.status();
  auto geojson = Read(dir / file["annotations"].get<std::string>());
  if (!geojson.ok()) return geojson.status();
  auto specs = maps::ParseLocationsGeoJson(*geojson, &grid->info());
  if (!specs.ok()) return specs.status();

  auto db = storage::Database::Open(":memory:", storage::SeekdMigrations());
  if (!db.ok()) return db.status();
  storage::NewMap new_map{"home", *yaml_text, *image, *yaml, *grid};
  auto map = storage::MapRepository(**db).Create(new_map);
  if (!map.ok()) return map.status();

  std::vector<Scenario> scenarios;
  const json& list =
      result.experiment == Experiment::kStrategies ? file["scenarios"] : file["configurations"];
  for (const auto& s : list) {
    Scenario sc;
    sc.name = s["name"].get<std::string>();
    for (const auto& t : s["targets"]) sc.targets.push_back(t.get<std::string>());
    for (const auto& t : s["truth"]) {
      sc.truth.push_back(
          {t["object"].get<std::string>(), {t["xy"][0].get<double>(), t["xy"][1].get<double>()}});
      sc.truth_location[t["object"].get<std::string>()] = t["location"].get<std::string>();
    }
    const json& pose = s.contains("start_pose") ? s["start_pose"] : file["start_pose"];
    sc.start = {pose["x"].get<double>(), pose["y"].get<double>(), pose.value("yaw", 0.0)};
    if (s.contains("priors_override")) {
      for (const auto& [location, priors] : s["priors_override"].items()) {
        for (const auto& [object, category] : priors.items()) {
          sc.priors_override[location][object] = category.get<std::string>();
        }
      }
    }
    scenarios.push_back(std::move(sc));
  }

  planner::StrategyOptions strategy_options;
  if (file.contains("strategy_parameters")) {
    const json& p = file["strategy_parameters"];
    strategy_options.approach_distance_m =
        p.value("approach_distance_m", strategy_options.approach_distance_m);
    strategy_options.detect_timeout_s =
        p.value("detect_timeout_s", strategy_options.detect_timeout_s);
    strategy_options.turn_rad = p.value("turn_deg", 90.0) * M_PI / 180;
    strategy_options.step_m = p.value("step_m", strategy_options.step_m);
    strategy_options.lap_radius_m = p.value("lap_radius_m", strategy_options.lap_radius_m);
    strategy_options.min_stops_for_lap =
        p.value("min_stops_for_lap", strategy_options.min_stops_for_lap);
    strategy_options.precomputed_points =
        p.value("precomputed_points", strategy_options.precomputed_points);
  }
  const double speed = file.value("speed_mps", 0.3);

  server::CostmapCache costmaps;
  server::RobotRegistry robots(**db);
  server::EventLog log(**db);
  server::SearchExecutor executor(**db, costmaps, robots, log);
  storage::LocationRepository locations(**db);
  storage::ObjectRepository objects(**db);
  storage::SearchRepository searches(**db);

  for (size_t si = 0; si < scenarios.size(); ++si) {
    const Scenario& sc = scenarios[si];
    // Fresh furniture and priors for each scenario, then its overrides.
    auto imported = locations.Import(map->id, *specs, /*replace_existing=*/true);
    if (!imported.ok()) return imported.status();
    for (const auto& [location, priors] : sc.priors_override) {
      const auto it = std::find_if(imported->locations.begin(), imported->locations.end(),
                                   [&](const auto& l) { return l.spec.name == location; });
      if (it == imported->locations.end()) {
        return Status::InvalidArgument(sc.name + ": priors_override names unknown location '" +
                                       location + "'");
      }
      for (const auto& [object, category] : priors) {
        auto c = ParsePriorCategory(category);
        if (!c) return Status::InvalidArgument(sc.name + ": unknown category '" + category + "'");
        if (!objects.Get(object).ok()) (void)objects.Create(object);
        auto set = objects.SetPrior(it->id, object, *c);
        if (!set.ok()) return set.status();
      }
    }
    for (const std::string& variant : result.variants) {
      for (int rep = 0; rep < options.repetitions; ++rep) {
        const std::uint64_t seed = RunSeed(options.seed, si, rep);
        server::RobotConfig robot;
        robot.id = "lab-" + std::to_string(si) + "-" + variant + "-" + std::to_string(rep);
        robot.adapter = "sim";
        robot.sim.noise = options.noise;
        robot.sim.seed = seed;
        robot.sim.max_linear_mps = speed;
        robot.start = sc.start;
        robot.objects = sc.truth;
        SEEKD_RETURN_IF_ERROR(robots.AddConfigured(robot));

        server::StartRequest start;
        start.plan.map = map->id;
        start.plan.targets = sc.targets;
        start.plan.start = sc.start.xy();
        start.plan.seed = seed;
        start.plan.speed_mps = speed;
        start.has_start = true;
        start.robot = robot.id;
        start.strategy_options = strategy_options;
        if (result.experiment == Experiment::kStrategies) {
          start.strategy = *planner::ParseStrategy(variant);
        } else {
          start.strategy = planner::Strategy::kVisitOnly;
          start.plan.cost = *planner::ParseCostFunction(variant);
        }
        auto search = executor.Start(start);
        if (!search.ok()) return search.status().WithPrefix(sc.name + " " + variant);
        storage::SearchRecord record;
        while (true) {
          auto now = searches.Get(search->id);
          if (!now.ok()) return now.status();
          if (storage::IsFinal(now->state)) {
            record = *now;
            break;
          }
          std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        auto events = log.After(search->id, 0, 100000);
        if (!events.ok()) return events.status();

        RunRow row;
        row.scenario = sc.name;
        row.variant = variant;
        row.repetition = rep;
        row.seed = seed;
        row.targets = static_cast<int>(sc.targets.size());
        row.state = std::string(storage::ToString(record.state));
        std::set<std::string> reached;
        double last_target_reached = -1;
        std::set<std::string> target_locations;
        for (const auto& t : sc.targets) {
          if (sc.truth_location.count(t)) target_locations.insert(sc.truth_location.at(t));
        }
        for (const auto& e : *events) {
          if (e.kind() == v1::SearchEvent::LOCATION_DONE) ++row.locations_visited;
          if (e.kind() == v1::SearchEvent::VIEWPOINT_SKIPPED) ++row.viewpoints_skipped;
          if (e.kind() == v1::SearchEvent::ARRIVED && target_locations.count(e.location_name()) &&
              reached.insert(e.location_name()).second &&
              reached.size() == target_locations.size()) {
            last_target_reached = e.elapsed_s();
          }
          if (e.kind() == v1::SearchEvent::FINISHED) row.duration_s = e.elapsed_s();
        }
        if (result.experiment == Experiment::kStrategies) {
          row.objects_found = static_cast<int>(record.found.size());
        } else {
          for (const auto& t : sc.targets) {
            if (sc.truth_location.count(t) && reached.count(sc.truth_location.at(t)))
              ++row.objects_found;
          }
          // Navigation time until the last location holding a target was reached (the whole
          // run when one never was).
          if (last_target_reached >= 0) row.duration_s = last_target_reached;
        }
        if (auto sim = robots.SimOf(robot.id)) {
          const hw::SimStats stats = sim->stats();
          row.localisation_losses = stats.localisation_losses;
          row.distance_m = stats.distance_m;
        }
        result.rows.push_back(std::move(row));
      }
    }
  }
  return result;
}

std::string ToCsv(const std::vector<RunRow>& rows) {
  std::string out =
      "scenario,variant,repetition,seed,duration_s,objects_found,targets,locations_visited,"
      "viewpoints_skipped,localisation_losses,distance_m,state\n";
  for (const auto& r : rows) {
    out += r.scenario + "," + r.variant + "," + std::to_string(r.repetition) + "," +
           std::to_string(r.seed) + "," + Fixed(r.duration_s, 3) + "," +
           std::to_string(r.objects_found) + "," + std::to_string(r.targets) + "," +
           std::to_string(r.locations_visited) + "," + std::to_string(r.viewpoints_skipped) + "," +
           std::to_string(r.localisation_losses) + "," + Fixed(r.distance_m, 3) + "," + r.state +
           "\n";
  }
  return out;
}

namespace {

// Values of one measure per variant, ordered by (scenario, repetition) so that they pair up.
std::map<std::string, std::vector<double>> ByVariant(const LabResult& result, bool objects) {
  std::vector<RunRow> rows = result.rows;
  std::stable_sort(rows.begin(), rows.end(), [](const RunRow& a, const RunRow& b) {
    return std::tie(a.scenario, a.repetition) < std::tie(b.scenario, b.repetition);
  });
  std::map<std::string, std::vector<double>> out;
  for (const auto& r : rows) out[r.variant].push_back(objects ? r.objects_found : r.duration_s);
  return out;
}

std::string SummaryTable(const LabResult& result, bool objects, const std::string& unit) {
  const auto values = ByVariant(result, objects);
  std::string out = "| variant | n | median " + unit + " | IQR " + unit +
                    " | min | max |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& v : result.variants) {
    const Summary s = Summarise(values.count(v) ? values.at(v) : std::vector<double>{});
    out += "| " + v + " | " + std::to_string(s.n) + " | " + Fixed(s.median, 1) + " | " +
           Fixed(s.q1, 1) + "-" + Fixed(s.q3, 1) + " | " + Fixed(s.min, 1) + " | " +
           Fixed(s.max, 1) + " |\n";
  }
  return out;
}

std::string TestTable(const LabResult& result, bool objects) {
  const auto values = ByVariant(result, objects);
  std::string out =
      "| comparison | W+ | pairs | p (two-sided) | effect size (rank-biserial) | exact |\n"
      "| --- | --- | --- | --- | --- | --- |\n";
  for (size_t i = 0; i < result.variants.size(); ++i) {
    for (size_t j = i + 1; j < result.variants.size(); ++j) {
      const auto& a = values.at(result.variants[i]);
      const auto& b = values.at(result.variants[j]);
      if (a.size() != b.size()) continue;
      const RankTest t = WilcoxonSignedRank(a, b);
      out += "| " + result.variants[i] + " vs " + result.variants[j] + " | " +
             Fixed(t.statistic, 1) + " | " + std::to_string(t.n) + " | " + P(t.p_value) + " | " +
             Fixed(t.effect_size, 2) + " | " +
             (t.n == 0  ? "-"
              : t.exact ? "yes"
                        : "normal approx.") +
             " |\n";
    }
  }
  return out;
}

}  // namespace

std::string Report(const LabResult& result, const LabOptions& options) {
  std::string out;
  const bool strategies = result.experiment == Experiment::kStrategies;
  out +=
      strategies ? "# Experiment 1: search strategies\n\n" : "# Experiment 2: cost functions\n\n";
  out += "Scenario file `" + options.scenarios.filename().string() + "`, " +
         std::to_string(options.repetitions) + " repetitions per cell, seed " +
         std::to_string(options.seed) + ", simulator noise " + (options.noise ? "on" : "off") +
         ", " + std::to_string(result.rows.size()) +
         " runs. Runs of the same scenario and repetition share their seed across variants, so the "
         "tests are paired (Wilcoxon signed-rank, two-sided).\n\n";
  if (strategies) {
    out += "## Search duration (robot time)\n\n" + SummaryTable(result, false, "(s)") + "\n" +
           TestTable(result, false);
    out +=
        "\n## Objects found\n\n" + SummaryTable(result, true, "") + "\n" + TestTable(result, true);
  } else {
    out += "## Navigation time until every location holding a target was reached\n\n" +
           SummaryTable(result, false, "(s)") + "\n" + TestTable(result, false);
  }
  return out;
}

Result<std::vector<std::filesystem::path>> WritePlots(const LabResult& result,
                                                      const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> written;
  auto plot = [&](bool objects, const std::string& name, const std::string& title,
                  const std::string& label) -> Status {
    const auto values = ByVariant(result, objects);
    std::vector<BoxGroup> groups;
    for (const auto& v : result.variants)
      groups.push_back({v, values.count(v) ? values.at(v) : std::vector<double>{}});
    const auto path = dir / name;
    const std::string error = DrawBoxPlot(groups, {title, label, 640, 480}, path.string());
    if (!error.empty()) return Status::Internal(error);
    written.push_back(path);
    return Status::Ok();
  };
  if (result.experiment == Experiment::kStrategies) {
    SEEKD_RETURN_IF_ERROR(plot(false, "duration.png",
                               "Search duration per strategy (paper, fig. 2)", "duration (s)"));
    SEEKD_RETURN_IF_ERROR(
        plot(true, "objects.png", "Objects found per strategy (paper, fig. 3)", "objects found"));
  } else {
    SEEKD_RETURN_IF_ERROR(plot(false, "navigation.png",
                               "Navigation time per cost function (paper, fig. 4)",
                               "navigation time (s)"));
  }
  return written;
}

}  // namespace seekd::experiments
