#include "seekd/experiments/lab.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "seekd/experiments/box_plot.hpp"
#include "seekd/experiments/format.hpp"
#include "seekd/experiments/home_generator.hpp"
#include "seekd/experiments/in_process.hpp"
#include "seekd/experiments/statistics.hpp"
#include "seekd/maps/geojson.hpp"
#include "seekd/server/executor.hpp"
#include "seekd/server/object_models.hpp"
#include "seekd/storage/image_repository.hpp"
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
  Pose2D start;
  std::map<std::string, std::map<std::string, std::string>> priors_override;
};

// One home: its map and furniture, and the scenarios to run in it.
struct Home {
  std::string group;
  std::string yaml_text, image;
  maps::MapYaml yaml;
  maps::OccupancyGrid grid;
  std::vector<maps::LocationSpec> specs;
  std::vector<Scenario> scenarios;
  size_t first_index = 0;  // of its first scenario among all, for the seeds
};

struct Settings {
  Experiment experiment = Experiment::kStrategies;
  std::vector<std::string> variants;
  planner::StrategyOptions strategy_options;
  double speed_mps = 0.3;
  int repetitions = 1;
  bool noise = true;
  std::uint64_t seed = 1;
  std::string detector = "sim";
  std::filesystem::path images;
  hw::SimOptions sim;  // the detection curve's part of the simulator's options
};

// In experiment 2 the search stops once every location holding a target has been reached:
// the listener hears each stored event on the search's own thread and cancels it there, so
// where it stops does not depend on timing.
struct StopAtTargets {
  std::mutex mutex;
  std::set<std::string> remaining;  // location names of the current search
  server::SearchExecutor* executor = nullptr;

  void Hear(const std::string& search_id, const v1::SearchEvent& e) {
    if (e.kind() != v1::SearchEvent::ARRIVED) return;
    std::unique_lock lock(mutex);
    if (remaining.erase(e.location_name()) && remaining.empty()) {
      lock.unlock();
      (void)executor->Cancel(search_id);
    }
  }
};

// Each object of the scenario gets its picture as its reference image (once per database).
Status AddPictures(storage::Database& db, server::ObjectModels& models, const Scenario& sc,
                   const std::filesystem::path& images) {
  storage::ObjectRepository objects(db);
  storage::ImageRepository stored(db);
  for (const auto& o : sc.truth) {
    if (!objects.Get(o.name).ok()) SEEKD_RETURN_IF_ERROR(objects.Create(o.name).status());
    SEEKD_ASSIGN_OR_RETURN(auto listed, stored.ListObjectImages(o.name));
    if (!listed.empty()) continue;
    const auto path = images / "objects" / (o.name + ".jpg");
    std::ifstream in(path, std::ios::binary);
    if (!in) return Status::NotFound("no picture of " + o.name + " at " + path.string());
    std::ostringstream data;
    data << in.rdbuf();
    auto added = models.Add(o.name, data.str(), nullptr);
    if (!added.ok()) return added.status().WithPrefix(path.string());
  }
  return Status::Ok();
}

// One home's seekd, in process, on an in-memory database, and experiment 2's stopper.
struct LabServer : InProcessSeekd {
  explicit LabServer(std::unique_ptr<storage::Database> database)
      : InProcessSeekd(std::move(database)) {
    stopper.executor = &executor;
  }
  StopAtTargets stopper;
};

// Fresh furniture and priors for the scenario, then its overrides (and with detector opencv
// the objects' pictures).
Status SetScene(LabServer& lab, const std::string& map_id, const Home& home, const Scenario& sc,
                const Settings& settings) {
  storage::ObjectRepository objects(*lab.db);
  SEEKD_ASSIGN_OR_RETURN(auto imported, storage::LocationRepository(*lab.db).Import(
                                            map_id, home.specs, /*replace_existing=*/true));
  for (const auto& [location, priors] : sc.priors_override) {
    const std::string& wanted = location;  // a structured binding cannot be captured (clang 14)
    const auto it = std::find_if(imported.locations.begin(), imported.locations.end(),
                                 [&](const auto& l) { return l.spec.name == wanted; });
    if (it == imported.locations.end()) {
      return Status::InvalidArgument(sc.name + ": priors_override names unknown location '" +
                                     location + "'");
    }
    for (const auto& [object, category] : priors) {
      auto c = ParsePriorCategory(category);
      if (!c) return Status::InvalidArgument(sc.name + ": unknown category '" + category + "'");
      if (!objects.Get(object).ok()) (void)objects.Create(object);
      SEEKD_ASSIGN_OR_RETURN(auto set, objects.SetPrior(it->id, object, *c));
    }
  }
  if (settings.detector == "opencv") {
    SEEKD_RETURN_IF_ERROR(AddPictures(*lab.db, lab.models, sc, settings.images));
  }
  return Status::Ok();
}

// The simulated robot of one run.
server::RobotConfig LabRobot(const Settings& settings, const Scenario& sc, const std::string& id,
                             std::uint64_t seed) {
  server::RobotConfig robot;
  robot.id = id;
  robot.adapter = "sim";
  robot.sim = settings.sim;
  robot.sim.noise = settings.noise;
  robot.sim.seed = seed;
  robot.sim.max_linear_mps = settings.speed_mps;
  robot.start = sc.start;
  robot.objects = sc.truth;
  robot.detector = settings.detector;
  return robot;
}

// The search of one run: the variant is a strategy, or in experiment 2 a cost function.
server::StartRequest LabRequest(const Settings& settings, const Scenario& sc,
                                const std::string& map_id, const std::string& robot_id,
                                const std::string& variant, std::uint64_t seed) {
  server::StartRequest start;
  start.plan.map = map_id;
  start.plan.targets = sc.targets;
  start.plan.start = sc.start.xy();
  start.plan.seed = seed;
  start.plan.speed_mps = settings.speed_mps;
  start.has_start = true;
  start.robot = robot_id;
  start.strategy_options = settings.strategy_options;
  if (settings.experiment == Experiment::kCostFunctions) {
    start.strategy = planner::Strategy::kVisitOnly;
    start.plan.cost = *planner::ParseCostFunction(variant);
  } else {
    start.strategy = *planner::ParseStrategy(variant);
  }
  return start;
}

// What the events of a run say: the first plan, locations visited, viewpoints skipped, the
// duration and what was left unsearched; in experiment 2 the objects found are those whose
// location was reached, and the duration ends when the last of them was.
void ReadEvents(const std::vector<v1::SearchEvent>& events, const Scenario& sc,
                const std::set<std::string>& target_locations, bool visit_only, RunRow& row) {
  std::set<std::string> reached;
  double last_target_reached = -1;
  for (const auto& e : events) {
    if (e.kind() == v1::SearchEvent::PLAN_MADE) {
      for (const auto& name : e.order())
        row.first_plan += (row.first_plan.empty() ? "" : "|") + name;
    }
    if (visit_only ? e.kind() == v1::SearchEvent::ARRIVED
                   : e.kind() == v1::SearchEvent::LOCATION_DONE)
      ++row.locations_visited;
    if (e.kind() == v1::SearchEvent::VIEWPOINT_SKIPPED) ++row.viewpoints_skipped;
    if (e.kind() == v1::SearchEvent::ARRIVED && target_locations.count(e.location_name()) &&
        reached.insert(e.location_name()).second && reached.size() == target_locations.size()) {
      last_target_reached = e.elapsed_s();
    }
    if (e.kind() == v1::SearchEvent::FINISHED) {
      row.duration_s = e.elapsed_s();
      row.not_searched = e.unsearched_size();
      row.recovery_s = e.recovery_s();
    }
  }
  if (!visit_only) return;
  for (const auto& t : sc.targets) {
    if (sc.truth_location.count(t) && reached.count(sc.truth_location.at(t))) ++row.objects_found;
  }
  // Navigation time until the last location holding a target was reached (the whole run when
  // one never was).
  if (last_target_reached >= 0) row.duration_s = last_target_reached;
}

// One run: its robot, its search to the end, and its row.
Result<RunRow> RunOnce(LabServer& lab, const std::string& map_id, const Home& home, size_t si,
                       const std::string& variant, int rep, const Settings& settings) {
  const Scenario& sc = home.scenarios[si];
  const bool visit_only = settings.experiment == Experiment::kCostFunctions;
  std::set<std::string> target_locations;
  for (const auto& t : sc.targets) {
    if (sc.truth_location.count(t)) target_locations.insert(sc.truth_location.at(t));
  }
  const std::uint64_t seed = RunSeed(settings.seed, home.first_index + si, rep);
  const std::string robot_id =
      "lab-" + std::to_string(si) + "-" + variant + "-" + std::to_string(rep);
  SEEKD_RETURN_IF_ERROR(lab.robots.AddConfigured(LabRobot(settings, sc, robot_id, seed)));
  if (visit_only) {
    std::scoped_lock lock(lab.stopper.mutex);
    lab.stopper.remaining = target_locations;
  }
  auto search = lab.executor.Start(LabRequest(settings, sc, map_id, robot_id, variant, seed));
  if (!search.ok()) return search.status().WithPrefix(sc.name + " " + variant);
  storage::SearchRepository searches(*lab.db);
  SEEKD_ASSIGN_OR_RETURN(const auto record, AwaitEnd(searches, search->id));
  SEEKD_ASSIGN_OR_RETURN(auto events, lab.log.After(search->id, 0, 100000));

  RunRow row;
  row.group = home.group;
  row.scenario = sc.name;
  row.variant = variant;
  row.repetition = rep;
  row.seed = seed;
  row.targets = static_cast<int>(sc.targets.size());
  row.state = std::string(storage::ToString(record.state));
  if (!visit_only) row.objects_found = static_cast<int>(record.found.size());
  ReadEvents(events, sc, target_locations, visit_only, row);
  if (const auto stats = lab.robots.StatsOf(robot_id)) {
    row.localisation_losses = stats->localisation_losses;
    row.distance_m = stats->distance_m;
  }
  return row;
}

// Runs every (scenario, variant, repetition) of one home on its own database and executor.
Status RunHome(const Home& home, const Settings& settings, std::vector<RunRow>& rows) {
  SEEKD_ASSIGN_OR_RETURN(auto db, storage::Database::Open(":memory:", storage::SeekdMigrations()));
  storage::NewMap new_map{"home", home.yaml_text, home.image, home.yaml, home.grid};
  SEEKD_ASSIGN_OR_RETURN(auto map, storage::MapRepository(*db).Create(new_map));
  LabServer lab(std::move(db));
  if (settings.experiment == Experiment::kCostFunctions) {
    lab.log.SetListener(
        [&lab](const std::string& id, const v1::SearchEvent& e) { lab.stopper.Hear(id, e); });
  }
  for (size_t si = 0; si < home.scenarios.size(); ++si) {
    SEEKD_RETURN_IF_ERROR(SetScene(lab, map.id, home, home.scenarios[si], settings));
    for (const std::string& variant : settings.variants) {
      for (int rep = 0; rep < settings.repetitions; ++rep) {
        SEEKD_ASSIGN_OR_RETURN(auto row, RunOnce(lab, map.id, home, si, variant, rep, settings));
        rows.push_back(std::move(row));
      }
    }
  }
  return Status::Ok();
}

// A scenario of the file: its targets, where they truly are, the start, its prior overrides.
Scenario ScenarioOf(const json& s, const json& file) {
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
  return sc;
}

// The file's strategy_parameters over the defaults.
void ReadStrategyParameters(const json& p, planner::StrategyOptions& so) {
  so.approach_distance_m = p.value("approach_distance_m", so.approach_distance_m);
  so.detect_timeout_s = p.value("detect_timeout_s", so.detect_timeout_s);
  so.turn_rad = p.value("turn_deg", 90.0) * M_PI / 180;
  so.step_m = p.value("step_m", so.step_m);
  so.lap_radius_m = p.value("lap_radius_m", so.lap_radius_m);
  so.min_stops_for_lap = p.value("min_stops_for_lap", so.min_stops_for_lap);
  so.precomputed_points = p.value("precomputed_points", so.precomputed_points);
}

Result<Home> LoadScenarioFile(const LabOptions& options, Settings& settings) {
  SEEKD_ASSIGN_OR_RETURN(auto text, Read(options.scenarios));
  const json file = json::parse(text, nullptr, false);
  if (!file.is_object() || !file.contains("map") || !file.contains("annotations")) {
    return Status::InvalidArgument("'" + options.scenarios.string() + "' is not a scenario file");
  }
  settings.experiment =
      file.contains("strategies") ? Experiment::kStrategies : Experiment::kCostFunctions;
  const json& variants =
      settings.experiment == Experiment::kStrategies ? file["strategies"] : file["cost_functions"];
  for (const auto& v : variants) settings.variants.push_back(v.get<std::string>());

  // The home: map and furniture, as a client would import them.
  Home home;
  const auto dir = options.scenarios.parent_path();
  SEEKD_ASSIGN_OR_RETURN(auto yaml_text, Read(dir / file["map"].get<std::string>()));
  home.yaml_text = yaml_text;
  SEEKD_ASSIGN_OR_RETURN(auto yaml, maps::ParseMapYaml(yaml_text));
  home.yaml = yaml;
  std::string image_name = file["map"].get<std::string>();
  image_name = image_name.substr(0, image_name.rfind('.')) + ".pgm";
  SEEKD_ASSIGN_OR_RETURN(auto image, Read(dir / image_name));
  home.image = image;
  SEEKD_ASSIGN_OR_RETURN(auto grid, maps::DecodeMapImage(yaml, image));
  home.grid = std::move(grid);
  SEEKD_ASSIGN_OR_RETURN(auto geojson, Read(dir / file["annotations"].get<std::string>()));
  SEEKD_ASSIGN_OR_RETURN(auto specs, maps::ParseLocationsGeoJson(geojson, &home.grid.info()));
  home.specs = std::move(specs);

  const json& list =
      settings.experiment == Experiment::kStrategies ? file["scenarios"] : file["configurations"];
  for (const auto& s : list) home.scenarios.push_back(ScenarioOf(s, file));
  if (file.contains("strategy_parameters")) {
    ReadStrategyParameters(file["strategy_parameters"], settings.strategy_options);
  }
  settings.speed_mps = file.value("speed_mps", 0.3);
  return home;
}

}  // namespace

Result<storage::SearchRecord> AwaitEnd(storage::SearchRepository& searches, const std::string& id) {
  while (true) {
    SEEKD_ASSIGN_OR_RETURN(auto now, searches.Get(id));
    if (storage::IsFinal(now.state)) return now;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

Result<GeneratedHome> StudyHome(const std::string& layout, int index, std::uint64_t seed) {
  SEEKD_ASSIGN_OR_RETURN(auto options, HomeLayout(layout));
  std::uint64_t layout_seed = seed;
  for (char c : layout) layout_seed = layout_seed * 131 + static_cast<unsigned char>(c);
  options.seed = RunSeed(layout_seed, static_cast<size_t>(index), 0);
  char name[64];
  std::snprintf(name, sizeof name, "%s-%04d", layout.c_str(), index);
  auto generated = GenerateHome(options, name);
  if (!generated.ok()) return generated.status().WithPrefix(name);
  return generated;
}

namespace {

// A generated home as a one-scenario home.
Result<Home> GeneratedScenario(const std::string& layout, int index, std::uint64_t seed) {
  SEEKD_ASSIGN_OR_RETURN(auto generated, StudyHome(layout, index, seed));
  const std::string name = generated.name;
  Home home;
  home.group = layout;
  home.yaml_text = std::move(generated.yaml_text);
  home.image = std::move(generated.image);
  home.yaml = generated.yaml;
  home.grid = std::move(generated.grid);
  home.specs = std::move(generated.locations);
  Scenario sc;
  sc.name = name;
  sc.targets = generated.targets;
  for (const auto& t : generated.truth) {
    sc.truth.push_back({t.object, t.xy});
    sc.truth_location[t.object] = t.location;
  }
  sc.start = {generated.start.x(), generated.start.y(), generated.start.z()};
  home.scenarios.push_back(std::move(sc));
  return home;
}

// The home study: experiment 2 on generated homes, homes spread over worker threads, each with
// its own database and executor; rows are gathered in home order.
Status RunHomeStudy(const LabOptions& options, const Settings& settings, LabResult& result) {
  const size_t total = options.layouts.size() * static_cast<size_t>(options.homes);
  std::vector<std::vector<RunRow>> per_home(total);
  std::vector<Status> errors(total);
  std::atomic<size_t> next{0};
  const int threads = options.threads > 0
                          ? options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  {
    std::vector<std::jthread> workers;
    for (int t = 0; t < threads; ++t) {
      workers.emplace_back([&] {
        for (size_t k = next++; k < total; k = next++) {
          const std::string& layout = options.layouts[k / options.homes];
          const int index = static_cast<int>(k % options.homes);
          auto home = GeneratedScenario(layout, index, options.seed);
          if (!home.ok()) {
            errors[k] = home.status();
            continue;
          }
          home->first_index = k;
          errors[k] = RunHome(*home, settings, per_home[k]);
        }
      });
    }
  }
  for (const auto& e : errors) SEEKD_RETURN_IF_ERROR(e);
  for (auto& rows : per_home) {
    for (auto& r : rows) result.rows.push_back(std::move(r));
  }
  return Status::Ok();
}

}  // namespace

Result<LabResult> RunExperiment(const LabOptions& options) {
  Settings settings;
  settings.repetitions = options.repetitions;
  settings.noise = options.noise;
  settings.seed = options.seed;
  settings.detector = options.detector;
  settings.images = options.images;
  if (!options.detection_curve.empty()) {
    SEEKD_RETURN_IF_ERROR(hw::LoadDetectionCurve(options.detection_curve, settings.sim));
  }
  LabResult result;
  if (options.homes <= 0) {
    auto home = LoadScenarioFile(options, settings);
    if (!home.ok()) return home.status();
    result.experiment = settings.experiment;
    result.variants = settings.variants;
    result.groups = {""};
    SEEKD_RETURN_IF_ERROR(RunHome(*home, settings, result.rows));
    return result;
  }

  if (options.layouts.empty()) return Status::InvalidArgument("no home layouts given");
  for (const auto& layout : options.layouts) {
    if (auto o = HomeLayout(layout); !o.ok()) return o.status();
  }
  settings.experiment = Experiment::kCostFunctions;
  for (const auto& v : options.variants) {
    if (!planner::ParseCostFunction(v))
      return Status::InvalidArgument("unknown cost function '" + v + "'");
  }
  settings.variants = options.variants;
  result.experiment = settings.experiment;
  result.variants = settings.variants;
  result.groups = options.layouts;
  SEEKD_RETURN_IF_ERROR(RunHomeStudy(options, settings, result));
  return result;
}

std::string ToCsv(const std::vector<RunRow>& rows) {
  std::string out =
      "group,scenario,variant,repetition,seed,duration_s,objects_found,targets,locations_visited,"
      "viewpoints_skipped,localisation_losses,distance_m,state,first_plan,not_searched,"
      "recovery_s\n";
  for (const auto& r : rows) {
    out += r.group + "," + r.scenario + "," + r.variant + "," + std::to_string(r.repetition) + "," +
           std::to_string(r.seed) + "," + Fixed(r.duration_s, 3) + "," +
           std::to_string(r.objects_found) + "," + std::to_string(r.targets) + "," +
           std::to_string(r.locations_visited) + "," + std::to_string(r.viewpoints_skipped) + "," +
           std::to_string(r.localisation_losses) + "," + Fixed(r.distance_m, 3) + "," + r.state +
           "," + r.first_plan + "," + std::to_string(r.not_searched) + "," +
           Fixed(r.recovery_s, 3) + "\n";
  }
  return out;
}

namespace {

enum class Measure { kDuration, kObjects };

// The rows of one group, ordered by (scenario, repetition) so that variants pair up.
std::vector<RunRow> GroupRows(const LabResult& result, const std::string& group) {
  std::vector<RunRow> rows;
  for (const auto& r : result.rows)
    if (r.group == group) rows.push_back(r);
  std::stable_sort(rows.begin(), rows.end(), [](const RunRow& a, const RunRow& b) {
    return std::tie(a.scenario, a.repetition) < std::tie(b.scenario, b.repetition);
  });
  return rows;
}

std::map<std::string, std::vector<double>> ByVariant(const std::vector<RunRow>& rows, Measure m) {
  std::map<std::string, std::vector<double>> out;
  for (const auto& r : rows)
    out[r.variant].push_back(m == Measure::kObjects ? r.objects_found : r.duration_s);
  return out;
}

std::string SummaryTable(const LabResult& result, const std::vector<RunRow>& rows, Measure m,
                         const std::string& unit) {
  const auto values = ByVariant(rows, m);
  std::string out = "| variant | n | median " + unit + " | IQR " + unit +
                    " | mean | min | max |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& v : result.variants) {
    const Summary s = Summarise(values.count(v) ? values.at(v) : std::vector<double>{});
    out += "| " + v + " | " + std::to_string(s.n) + " | " + Fixed(s.median, 1) + " | " +
           Fixed(s.q1, 1) + "-" + Fixed(s.q3, 1) + " | " + Fixed(s.mean, 1) + " | " +
           Fixed(s.min, 1) + " | " + Fixed(s.max, 1) + " |\n";
  }
  return out;
}

std::string TestTable(const LabResult& result, const std::vector<RunRow>& rows, Measure m) {
  const auto values = ByVariant(rows, m);
  std::map<std::string, std::vector<std::string>> plans;
  for (const auto& r : rows) plans[r.variant].push_back(r.first_plan);
  std::string out =
      "| comparison | W+ | pairs differing | p (two-sided) | effect size (rank-biserial) | exact "
      "| same first plan |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (size_t i = 0; i < result.variants.size(); ++i) {
    for (size_t j = i + 1; j < result.variants.size(); ++j) {
      const std::string& va = result.variants[i];
      const std::string& vb = result.variants[j];
      if (!values.count(va) || !values.count(vb)) continue;
      const auto& a = values.at(va);
      const auto& b = values.at(vb);
      if (a.size() != b.size()) continue;
      const RankTest t = WilcoxonSignedRank(a, b);
      size_t same = 0;
      for (size_t k = 0; k < a.size(); ++k) same += plans[va][k] == plans[vb][k];
      out += "| " + va + " vs " + vb + " | " + Fixed(t.statistic, 1) + " | " + std::to_string(t.n) +
             " of " + std::to_string(a.size()) + " | " + P(t.p_value) + " | " +
             Fixed(t.effect_size, 2) + " | " +
             (t.n == 0  ? "-"
              : t.exact ? "yes"
                        : "normal approx.") +
             " | " + Fixed(a.empty() ? 0 : 100.0 * same / a.size(), 0) + "% |\n";
    }
  }
  return out;
}

// What happened on the way: visits, skipped viewpoints, localisation losses, distance.
std::string RunTable(const LabResult& result, const std::vector<RunRow>& rows) {
  std::string out =
      "| variant | locations visited (median) | viewpoints skipped (total) | runs with a skip "
      "| localisation losses (total) | runs with a loss | distance driven (median m) | not "
      "finished as expected | runs with a location not searched | runs with a recovery | "
      "recovery time (total s) |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& v : result.variants) {
    std::vector<double> visited, distance;
    int skipped = 0, with_skip = 0, losses = 0, with_loss = 0, odd = 0, unsearched = 0;
    int recovered = 0;
    double recovery_s = 0;
    for (const auto& r : rows) {
      if (r.variant != v) continue;
      visited.push_back(r.locations_visited);
      distance.push_back(r.distance_m);
      skipped += r.viewpoints_skipped;
      with_skip += r.viewpoints_skipped > 0;
      losses += r.localisation_losses;
      with_loss += r.localisation_losses > 0;
      const bool expected = result.experiment == Experiment::kStrategies
                                ? r.state == "SUCCEEDED" || r.state == "EXHAUSTED"
                                : r.objects_found == r.targets;
      odd += !expected;
      unsearched += r.not_searched > 0;
      recovered += r.recovery_s > 0;
      recovery_s += r.recovery_s;
    }
    out += "| " + v + " | " + Fixed(Summarise(visited).median, 1) + " | " +
           std::to_string(skipped) + " | " + std::to_string(with_skip) + " | " +
           std::to_string(losses) + " | " + std::to_string(with_loss) + " | " +
           Fixed(Summarise(distance).median, 1) + " | " + std::to_string(odd) + " | " +
           std::to_string(unsearched) + " | " + std::to_string(recovered) + " | " +
           Fixed(recovery_s, 1) + " |\n";
  }
  return out;
}

}  // namespace

std::string Report(const LabResult& result, const LabOptions& options) {
  std::string out;
  const bool strategies = result.experiment == Experiment::kStrategies;
  const bool study = options.homes > 0;
  out += strategies ? "# Experiment 1: search strategies\n\n"
         : study    ? "# Experiment 2 on generated homes: cost functions\n\n"
                    : "# Experiment 2: cost functions\n\n";
  if (study) {
    out += std::to_string(options.homes) + " generated homes per layout, " +
           std::to_string(options.repetitions) + " run(s) per (home, cost function), seed " +
           std::to_string(options.seed);
  } else {
    out += "Scenario file `" + options.scenarios.filename().string() + "`, " +
           std::to_string(options.repetitions) + " repetitions per cell, seed " +
           std::to_string(options.seed);
  }
  out += ", simulator noise " + std::string(options.noise ? "on" : "off") +
         (options.detection_curve.empty()
              ? ""
              : ", detections as the measured detector `" +
                    options.detection_curve.filename().string() + "` makes them") +
         ", " + std::to_string(result.rows.size()) +
         " runs. Runs of the same scenario and repetition share their seed across variants, so the "
         "tests are paired (Wilcoxon signed-rank, two-sided; pairs with equal values drop out, as "
         "in R).\n";
  if (!strategies) {
    out +=
        "\nNavigation time: until every location holding a target was reached (the search is "
        "stopped there; `visit-only`, as in the paper). \"Same first plan\": the share of pairs "
        "whose first visiting order is identical.\n";
  }
  for (const auto& group : result.groups) {
    const std::vector<RunRow> rows = GroupRows(result, group);
    const std::string h = group.empty() ? "## " : "### ";
    if (!group.empty()) out += "\n## Layout `" + group + "`\n";
    if (strategies) {
      out += "\n" + h + "Search duration (robot time)\n\n" +
             SummaryTable(result, rows, Measure::kDuration, "(s)") + "\n" +
             TestTable(result, rows, Measure::kDuration);
      out += "\n" + h + "Objects found\n\n" + SummaryTable(result, rows, Measure::kObjects, "") +
             "\n" + TestTable(result, rows, Measure::kObjects);
    } else {
      out += "\n" + h + "Navigation time until every location holding a target was reached\n\n" +
             SummaryTable(result, rows, Measure::kDuration, "(s)") + "\n" +
             TestTable(result, rows, Measure::kDuration);
    }
    out += "\n" + h + "On the way\n\n" + RunTable(result, rows);
  }
  return out;
}

Result<std::vector<std::filesystem::path>> WritePlots(const LabResult& result,
                                                      const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> written;
  // One figure per measure and group (layout), e.g. navigation.png or navigation-large.png.
  auto plot = [&](Measure m, const std::string& stem, const std::string& title,
                  const std::string& label) -> Status {
    for (const auto& g : result.groups) {
      const auto values = ByVariant(GroupRows(result, g), m);
      std::vector<BoxGroup> groups;
      for (const auto& v : result.variants)
        groups.push_back({v, values.count(v) ? values.at(v) : std::vector<double>{}});
      const auto path = dir / (g.empty() ? stem + ".png" : stem + "-" + g + ".png");
      const std::string error =
          DrawBoxPlot(groups, {g.empty() ? title : title + ", " + g + " homes", label, 640, 480},
                      path.string());
      if (!error.empty()) return Status::Internal(error);
      written.push_back(path);
    }
    return Status::Ok();
  };
  if (result.experiment == Experiment::kStrategies) {
    SEEKD_RETURN_IF_ERROR(plot(Measure::kDuration, "duration",
                               "Search duration per strategy (paper, fig. 2)", "duration (s)"));
    SEEKD_RETURN_IF_ERROR(plot(Measure::kObjects, "objects",
                               "Objects found per strategy (paper, fig. 3)", "objects found"));
  } else if (result.groups.size() == 1 && result.groups[0].empty()) {
    SEEKD_RETURN_IF_ERROR(plot(Measure::kDuration, "navigation",
                               "Navigation time per cost function (paper, fig. 4)",
                               "navigation time (s)"));
  } else {
    SEEKD_RETURN_IF_ERROR(plot(Measure::kDuration, "navigation",
                               "Navigation time per cost function", "navigation time (s)"));
  }
  return written;
}

}  // namespace seekd::experiments
