#pragma once
// The paper's experiments rerun in simulation on the code path that serves real searches: the
// scenario's map and furniture go into a SQLite database, a simulated robot per run (noise on,
// seeded) goes into the robot registry, and the search executor runs each search on the
// simulator's virtual clock.
//
// Experiment 1 (a file with "strategies", e.g. hallway-scenarios.json): every scenario, both
// strategies, `repetitions` runs each; measured: search duration and objects found.
// Experiment 2 (a file with "cost_functions", e.g. arena-scenarios.json): every configuration,
// each cost function, with the search at each location skipped (visit-only); a location's objects
// count as found when it is reached; measured: navigation time until every location holding a
// target has been reached; the search is stopped there.
// The home study (`homes` > 0, no scenario file): experiment 2 on that many generated homes of
// each layout (see home_generator.hpp), one run per (home, cost function, repetition).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/experiments/home_generator.hpp"

namespace seekd::experiments {

struct LabOptions {
  std::filesystem::path scenarios;  // a scenario file, e.g. data/arena-scenarios.json
  int repetitions = 30;
  std::uint64_t seed = 1;
  bool noise = true;
  // The home study, instead of a scenario file: generated homes per layout.
  int homes = 0;
  std::vector<std::string> layouts = {"small", "large", "hall"};
  int threads = 0;  // homes run in parallel; 0: one per core
  // The study's cost functions (any of normal, weighted, quadratic, expected_time).
  std::vector<std::string> variants = {"normal", "weighted", "quadratic"};
  // "sim" (the simulator's coin toss) or "opencv": recognition in the simulated camera's
  // frames, each object's reference image read from images/objects/<object>.jpg.
  std::string detector = "sim";
  std::filesystem::path images = "data/images";
  // With detector sim: the coin toss follows this measured detector instead of
  // detect_probability (hw::LoadDetectionCurve; data/category-detector.json); empty: none.
  std::filesystem::path detection_curve;
};

enum class Experiment { kStrategies, kCostFunctions };

// One run: a row of the CSV.
struct RunRow {
  std::string group;  // the home layout in the study; empty for a scenario file
  std::string scenario;
  std::string variant;  // strategy or cost function
  int repetition = 0;
  std::uint64_t seed = 0;
  double duration_s = 0;  // experiment 1: search time; 2: navigation time to the last target
  int objects_found = 0;
  int targets = 0;
  int locations_visited = 0;
  int viewpoints_skipped = 0;
  int localisation_losses = 0;
  double distance_m = 0;
  std::string state;  // the search's final state (experiment 2: CANCELLED once all were reached)
  std::string first_plan;  // the first plan's order, location names joined by '|'
  int not_searched = 0;    // locations the search names as not searched (its FINISHED event)
  double recovery_s = 0;   // robot time spent in recoveries (its FINISHED event)
};

struct LabResult {
  Experiment experiment = Experiment::kStrategies;
  std::vector<std::string> groups;    // the study's layouts; one empty group otherwise
  std::vector<std::string> variants;  // in the file's order
  std::vector<RunRow> rows;
};

// Runs every (scenario, variant, repetition). INVALID_ARGUMENT for a file that is not a
// scenario file or an unknown layout; NOT_FOUND when its map or annotations are missing. Runs
// with the same scenario and repetition share their seed across variants, so they are paired.
// The rows come in the same order whatever the number of threads.
[[nodiscard]] Result<LabResult> RunExperiment(const LabOptions& options);

// The study's home number `index` of a layout for a base seed, as RunExperiment generates it.
[[nodiscard]] Result<GeneratedHome> StudyHome(const std::string& layout, int index,
                                              std::uint64_t seed);

std::string ToCsv(const std::vector<RunRow>& rows);

// Median/IQR tables per variant and two-sided Wilcoxon signed-rank tests between variants
// (runs are paired by scenario and repetition), with p-values and effect sizes, in Markdown.
std::string Report(const LabResult& result, const LabOptions& options);

// The box plots: experiment 1 writes duration.png and objects.png (the paper's figures 2 and
// 3), experiment 2 navigation.png (figure 4). Returns the files written.
[[nodiscard]] Result<std::vector<std::filesystem::path>> WritePlots(
    const LabResult& result, const std::filesystem::path& dir);

}  // namespace seekd::experiments
