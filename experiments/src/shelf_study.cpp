#include "seekd/experiments/shelf_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <random>

#include "seekd/experiments/home_generator.hpp"
#include "seekd/experiments/in_process.hpp"
#include "seekd/experiments/lab.hpp"
#include "seekd/experiments/statistics.hpp"
#include "seekd/hw/sim/robot.hpp"
#include "seekd/server/planning.hpp"

namespace seekd::experiments {
namespace {

constexpr std::array<const char*, 3> kLevelWords = {"low", "middle", "top"};
constexpr std::array<const char*, 2> kVariants = {"flat", "levels"};

double Draw(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// A generated home with shelving units, and its targets on their levels.
struct ShelfHome {
  GeneratedHome home;
  std::vector<hw::SimObject> truth;
  std::map<std::string, std::string> level_of;  // target -> "low", "middle", "top"
};

// Turns up to `options.shelving_units` of the home's shelves and cabinets (0.3 to 0.6 m deep)
// into units with three levels.
std::vector<size_t> MakeShelvingUnits(const ShelfStudyOptions& o, std::mt19937_64& rng,
                                      GeneratedHome& home) {
  std::vector<size_t> units;
  for (size_t i = 0; i < home.locations.size(); ++i) {
    const std::string& name = home.locations[i].name;
    if (name.rfind("shelf ", 0) == 0 || name.rfind("cabinet ", 0) == 0) units.push_back(i);
  }
  std::shuffle(units.begin(), units.end(), rng);
  units.resize(std::min<size_t>(units.size(), static_cast<size_t>(o.shelving_units)));
  for (size_t u : units) {
    maps::LocationSpec& spec = home.locations[u];
    spec.levels = {{Draw(rng, o.low_min_m, o.low_max_m), {}, {}, {}},
                   {Draw(rng, o.middle_min_m, o.middle_max_m), {}, {}, {}},
                   {Draw(rng, o.top_min_m, o.top_max_m), {}, {}, {}}};
    spec.height_m = spec.levels.back().height_m;
  }
  return units;
}

// Each target on a level of a unit (where it is likely), at a point of its inner 70 %; the other
// objects stay where the generator put them, on flat furniture.
void PutTargetsOnShelves(const std::vector<size_t>& units, std::mt19937_64& rng, ShelfHome& out) {
  for (const auto& placed : out.home.truth) {
    const bool target = std::count(out.home.targets.begin(), out.home.targets.end(), placed.object);
    if (!target) out.truth.push_back({placed.object, placed.xy});
  }
  for (const auto& target : out.home.targets) {
    maps::LocationSpec& unit = out.home.locations[units[rng() % units.size()]];
    const size_t level = rng() % 3;
    Eigen::Vector2d lo = unit.polygon.front(), hi = unit.polygon.front();
    for (const auto& v : unit.polygon) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    const Eigen::Vector2d c = (lo + hi) / 2, half = (hi - lo) * 0.35;
    Eigen::Vector2d xy(c.x() + Draw(rng, -half.x(), half.x()),
                       c.y() + Draw(rng, -half.y(), half.y()));
    if (!maps::ContainsEvenOdd(unit.polygon, xy)) xy = maps::Centroid(unit.polygon);
    unit.priors[target] = PriorCategory::kLikely;
    out.truth.push_back({target, xy, unit.levels[level].height_m});
    out.level_of[target] = kLevelWords[level];
  }
}

Result<ShelfHome> MakeShelfHome(const ShelfStudyOptions& o, int index) {
  SEEKD_ASSIGN_OR_RETURN(auto generated, StudyHome(o.layout, index, o.seed));
  ShelfHome out{std::move(generated), {}, {}};
  std::mt19937_64 rng(o.seed * 7919 + static_cast<std::uint64_t>(index));
  const auto units = MakeShelvingUnits(o, rng, out.home);
  if (!units.empty()) PutTargetsOnShelves(units, rng, out);
  return out;
}

server::RobotConfig ShelfRobot(const ShelfStudyOptions& o, const ShelfHome& h,
                               const std::string& id, std::uint64_t seed) {
  server::RobotConfig robot;
  robot.id = id;
  robot.adapter = "sim";
  robot.sim.noise = o.noise;
  robot.sim.seed = seed;
  robot.sim.camera_height_m = o.camera_height_m;
  robot.sim.camera_pitch_min_rad = o.pitch_min_rad;
  robot.sim.camera_pitch_max_rad = o.pitch_max_rad;
  robot.start = Pose2D{h.home.start.x(), h.home.start.y(), h.home.start.z()};
  robot.objects = h.truth;
  return robot;
}

server::StartRequest ShelfRequest(const ShelfHome& h, const std::string& map_id,
                                  const std::string& robot, bool levels, std::uint64_t seed) {
  server::StartRequest start;
  start.plan.map = map_id;
  start.plan.targets = h.home.targets;
  start.plan.start = {h.home.start.x(), h.home.start.y()};
  start.plan.seed = seed;
  start.has_start = true;
  start.start_yaw = h.home.start.z();
  start.robot = robot;
  start.stop_when_found = true;
  start.strategy_options.look_at_levels = levels;
  return start;
}

// The planner's wall time for the plan the search starts with (the costmap already cached by the
// search, as it is for a search's replans).
Result<double> PlanMs(InProcessSeekd& lab, const server::StartRequest& start,
                      const server::RobotConfig& robot) {
  search::PlanRequest plan = start.plan;
  plan.strategy_options = start.strategy_options;
  plan.camera = hw::CameraModelOf(robot.sim);
  const auto t0 = std::chrono::steady_clock::now();
  SEEKD_RETURN_IF_ERROR(server::MakePlan(*lab.db, lab.costmaps, plan).status());
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// One variant's search of one home: its row and each target's find.
Status SearchOnce(InProcessSeekd& lab, const std::string& map_id, const ShelfHome& h, int index,
                  size_t variant, const ShelfStudyOptions& o, ShelfStudy& study) {
  const std::string robot = std::string(kVariants[variant]) + "-" + std::to_string(index);
  const std::uint64_t seed = o.seed * 1000003 + static_cast<std::uint64_t>(index);
  const server::RobotConfig config = ShelfRobot(o, h, robot, seed);
  SEEKD_RETURN_IF_ERROR(lab.robots.AddConfigured(config));
  const server::StartRequest request = ShelfRequest(h, map_id, robot, variant == 1, seed);
  const auto t0 = std::chrono::steady_clock::now();
  auto search = lab.executor.Start(request);
  if (!search.ok()) return search.status().WithPrefix(h.home.name);
  storage::SearchRepository searches(*lab.db);
  SEEKD_ASSIGN_OR_RETURN(const auto record, AwaitEnd(searches, search->id));
  const auto t1 = std::chrono::steady_clock::now();
  SEEKD_ASSIGN_OR_RETURN(auto events, lab.log.After(search->id, 0, 100000));
  ShelfSearch row{index,
                  kVariants[variant],
                  std::string(storage::ToString(record.state)),
                  0,
                  std::chrono::duration<double, std::milli>(t1 - t0).count(),
                  0,
                  0};
  SEEKD_ASSIGN_OR_RETURN(row.plan_ms, PlanMs(lab, request, config));
  for (const auto& e : events) {
    if (e.kind() == v1::SearchEvent::LOOKED || e.kind() == v1::SearchEvent::DETECTION) ++row.looks;
    if (e.kind() == v1::SearchEvent::FINISHED) row.robot_s = e.elapsed_s();
  }
  study.searches.push_back(row);
  for (const auto& target : h.home.targets) {
    const bool found = std::count(record.found.begin(), record.found.end(), target) > 0;
    study.finds.push_back({index, kVariants[variant], target, h.level_of.at(target), found});
  }
  return Status::Ok();
}

Status RunShelfHome(const ShelfStudyOptions& o, int index, ShelfStudy& study) {
  SEEKD_ASSIGN_OR_RETURN(const ShelfHome h, MakeShelfHome(o, index));
  if (h.level_of.empty()) {
    ++study.skipped_homes;  // no shelf or cabinet to make a unit of
    return Status::Ok();
  }
  SEEKD_ASSIGN_OR_RETURN(auto db, storage::Database::Open(":memory:", storage::SeekdMigrations()));
  storage::NewMap new_map{"home", h.home.yaml_text, h.home.image, h.home.yaml, h.home.grid};
  SEEKD_ASSIGN_OR_RETURN(auto map, storage::MapRepository(*db).Create(new_map));
  SEEKD_RETURN_IF_ERROR(
      storage::LocationRepository(*db).Import(map.id, h.home.locations, false).status());
  InProcessSeekd lab(std::move(db));
  for (size_t variant = 0; variant < kVariants.size(); ++variant) {
    SEEKD_RETURN_IF_ERROR(SearchOnce(lab, map.id, h, index, variant, o, study));
  }
  return Status::Ok();
}

}  // namespace

Result<ShelfStudy> RunShelfStudy(const ShelfStudyOptions& options) {
  if (options.homes < 1 || options.shelving_units < 1) {
    return Status::InvalidArgument("the shelf study needs at least one home and one unit");
  }
  ShelfStudy study;
  for (int index = 0; index < options.homes; ++index) {
    SEEKD_RETURN_IF_ERROR(RunShelfHome(options, index, study));
  }
  return study;
}

std::string ShelfStudyCsv(const ShelfStudy& study) {
  std::string out = "home,variant,object,level,found\n";
  for (const auto& f : study.finds) {
    out += fmt::format("{},{},{},{},{}\n", f.home, f.variant, f.object, f.level, f.found ? 1 : 0);
  }
  out += "\nhome,variant,state,robot_s,wall_ms,plan_ms,looks\n";
  for (const auto& s : study.searches) {
    out += fmt::format("{},{},{},{:.1f},{:.1f},{:.1f},{}\n", s.home, s.variant, s.state, s.robot_s,
                       s.wall_ms, s.plan_ms, s.looks);
  }
  return out;
}

namespace {

// "41 of 44 (93.2 %)" of the finds of `variant` on `level` ("" for every level).
std::string FoundShare(const ShelfStudy& study, const std::string& variant,
                       const std::string& level, double* share = nullptr) {
  int n = 0, found = 0;
  for (const auto& f : study.finds) {
    if (f.variant != variant || (!level.empty() && f.level != level)) continue;
    ++n;
    found += f.found ? 1 : 0;
  }
  const double s = n > 0 ? static_cast<double>(found) / n : 0;
  if (share != nullptr) *share = s;
  return fmt::format("{} of {} ({:.1f} %)", found, n, 100 * s);
}

Summary Of(const ShelfStudy& study, const std::string& variant, double ShelfSearch::*field) {
  std::vector<double> values;
  for (const auto& s : study.searches) {
    if (s.variant == variant) values.push_back(s.*field);
  }
  return Summarise(values);
}

}  // namespace

std::string ShelfStudyReport(const ShelfStudy& study, const ShelfStudyOptions& o) {
  std::string out = fmt::format(
      "# Shelves: flat search against level by level\n\n{} {} homes (seed {}; {} without a shelf "
      "or cabinet skipped), up to {} shelving units "
      "each (levels at {:.1f}-{:.1f}, {:.1f}-{:.1f} and {:.1f}-{:.1f} m), every target on one "
      "level of one unit; the camera {:.2f} m up on a head that tilts {:.0f} to {:.0f} degrees "
      "down (resting at 20); detector noise {}; step-by-step, stop when found.\n\n",
      o.homes, o.layout, o.seed, study.skipped_homes, o.shelving_units, o.low_min_m, o.low_max_m,
      o.middle_min_m, o.middle_max_m, o.top_min_m, o.top_max_m, o.camera_height_m,
      o.pitch_min_rad * 180 / M_PI, o.pitch_max_rad * 180 / M_PI, o.noise ? "on" : "off");
  out +=
      "| search | low | middle | top | all | robot time, median (IQR) | seekd wall time, "
      "median | a plan, median |\n|---|---|---|---|---|---|---|---|\n";
  for (const char* variant : kVariants) {
    const Summary robot = Of(study, variant, &ShelfSearch::robot_s);
    const Summary wall = Of(study, variant, &ShelfSearch::wall_ms);
    const Summary plan = Of(study, variant, &ShelfSearch::plan_ms);
    out += fmt::format(
        "| {} | {} | {} | {} | {} | {:.0f} s ({:.0f}-{:.0f}) | {:.0f} ms | {:.1f} ms |\n", variant,
        FoundShare(study, variant, "low"), FoundShare(study, variant, "middle"),
        FoundShare(study, variant, "top"), FoundShare(study, variant, ""), robot.median, robot.q1,
        robot.q3, wall.median, plan.median);
  }
  double levels_share = 0;
  FoundShare(study, "levels", "", &levels_share);
  out += fmt::format("\nTarget: at least 95 % found level by level: {:.1f} %, {}.\n",
                     100 * levels_share, levels_share >= 0.95 ? "met" : "not met");
  return out;
}

}  // namespace seekd::experiments
