// The experiment runner on a tiny configuration: the rows it should write, the same CSV for the
// same seed, and figures that decode.
#include "seekd/experiments/lab.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "test_support.hpp"

namespace seekd::experiments {
namespace {

using seekd::testing::ReferenceData;

TEST(LabTest, StrategiesExperimentWritesARowPerRunAndIsReproducible) {
  LabOptions options;
  options.scenarios = ReferenceData("hallway-scenarios.json");
  options.repetitions = 2;
  options.seed = 5;
  auto a = RunExperiment(options);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->experiment, Experiment::kStrategies);
  EXPECT_EQ(a->variants, (std::vector<std::string>{"step-by-step", "precomputed-points"}));
  ASSERT_EQ(a->rows.size(), 6u * 2 * 2);  // six scenarios, two strategies, two repetitions
  for (const auto& r : a->rows) {
    EXPECT_GT(r.duration_s, 0) << r.scenario;
    EXPECT_LE(r.objects_found, r.targets);
    EXPECT_EQ(r.locations_visited, 1);  // the hallway has one table
    EXPECT_TRUE(r.state == "SUCCEEDED" || r.state == "EXHAUSTED") << r.state;
    EXPECT_GT(r.distance_m, 0);
  }
  // Paired: both strategies of a (scenario, repetition) share the seed.
  EXPECT_EQ(a->rows[0].seed, a->rows[2].seed);
  const std::string csv = ToCsv(a->rows);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 24);
  auto b = RunExperiment(options);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(ToCsv(b->rows), csv);
  options.seed = 6;
  auto c = RunExperiment(options);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(ToCsv(c->rows), csv);

  seekd::testing::TempDir dir;
  auto plots = WritePlots(*a, dir.path());
  ASSERT_TRUE(plots.ok()) << plots.status().ToString();
  ASSERT_EQ(plots->size(), 2u);
  for (const auto& p : *plots) EXPECT_FALSE(cv::imread(p.string()).empty()) << p;
  const std::string report = Report(*a, options);
  EXPECT_NE(report.find("step-by-step vs precomputed-points"), std::string::npos);
  EXPECT_NE(report.find("median"), std::string::npos);
}

TEST(LabTest, CostFunctionsExperimentMeasuresNavigationToTheTargets) {
  LabOptions options;
  options.scenarios = ReferenceData("arena-scenarios.json");
  options.repetitions = 2;
  options.noise = false;  // exact: every target location is reached
  auto result = RunExperiment(options);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->experiment, Experiment::kCostFunctions);
  ASSERT_EQ(result->rows.size(), 3u * 3 * 2);
  for (const auto& r : result->rows) {
    EXPECT_EQ(r.objects_found, r.targets) << r.scenario << " " << r.variant;
    // Stopped once the last location holding a target was reached: never past the arena's
    // five pieces, and the first plan names them all.
    EXPECT_EQ(r.state, "CANCELLED");
    EXPECT_GE(r.locations_visited, 1);
    EXPECT_LE(r.locations_visited, 5);
    EXPECT_EQ(std::count(r.first_plan.begin(), r.first_plan.end(), '|'), 4) << r.first_plan;
    EXPECT_EQ(r.viewpoints_skipped, 0);
    EXPECT_EQ(r.localisation_losses, 0);
    EXPECT_GT(r.duration_s, 0);
  }
  // Repetitions differ by their seed (the viewpoints are sampled anew), a rerun not at all.
  auto again = RunExperiment(options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(ToCsv(again->rows), ToCsv(result->rows));
  seekd::testing::TempDir dir;
  auto plots = WritePlots(*result, dir.path());
  ASSERT_TRUE(plots.ok());
  ASSERT_EQ(plots->size(), 1u);
  EXPECT_FALSE(cv::imread(plots->front().string()).empty());
}

// On large generated homes with the simulator's noise on, every search reaches every
// location that holds a target (recoveries, retries and a bounded localisation error). Before,
// 67-74 of 250 such runs per cost function ended without reaching them, labelled EXHAUSTED.
// (Each run is stopped once they are reached, so it ends CANCELLED.)
TEST(LabTest, LongNoisySearchesOnLargeHomesReachEveryTargetLocation) {
  LabOptions options;
  options.homes = 8;
  options.layouts = {"large"};
  options.repetitions = 1;
  auto result = RunExperiment(options);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  ASSERT_EQ(result->rows.size(), 8u * 3);
  int losses = 0;
  for (const auto& r : result->rows) {
    EXPECT_EQ(r.objects_found, r.targets) << r.scenario << " " << r.variant << " " << r.state;
    EXPECT_EQ(r.state, "CANCELLED") << r.scenario << " " << r.variant;
    losses += r.localisation_losses;
  }
  EXPECT_GT(losses, 0);  // the noise was on
}

// An experiment 1 file (both strategies) for an exported home, looking for an object that is
// nowhere in it: every location where it may be has to be searched.
std::filesystem::path FullSearchScenario(const std::filesystem::path& dir,
                                         const std::string& home) {
  std::ifstream in(dir / (home + "-scenarios.json"));
  nlohmann::json file = nlohmann::json::parse(in);
  nlohmann::json scenario = {{"name", home},
                             {"targets", {"glasses"}},
                             {"truth", nlohmann::json::array()},
                             {"start_pose", file["start_pose"]}};
  for (const auto& t : file["configurations"][0]["truth"]) {
    if (t["object"] != "glasses") scenario["truth"].push_back(t);
  }
  file.erase("configurations");
  file.erase("cost_functions");
  file.erase("start_pose");
  file["strategies"] = {"step-by-step", "precomputed-points"};
  file["scenarios"] = nlohmann::json::array({scenario});
  const std::filesystem::path out = dir / (home + "-full.json");
  std::ofstream(out) << file.dump(1);
  return out;
}

// Long searches with the simulator's noise on, each strategy searching the pieces of
// large generated homes (about 35 each) one after the other: every one is searched, and the
// search is EXHAUSTED, not INCOMPLETE.
TEST(LabTest, LongNoisyFullSearchesOnLargeHomesSearchEveryLocation) {
  seekd::testing::TempDir dir;
  int runs = 0, losses = 0, recovered = 0;
  for (int index = 0; index < 3; ++index) {
    auto home = StudyHome("large", index, 1);
    ASSERT_TRUE(home.ok()) << home.status().ToString();
    ASSERT_TRUE(ExportHome(*home, dir.path().string()).ok());
    LabOptions options;
    options.scenarios = FullSearchScenario(dir.path(), home->name);
    options.repetitions = 2;
    auto result = RunExperiment(options);
    ASSERT_TRUE(result.ok()) << result.status().ToString();
    ASSERT_EQ(result->rows.size(), 2u * 2);
    for (const auto& r : result->rows) {
      EXPECT_EQ(r.state, "EXHAUSTED") << home->name << " " << r.variant << " " << r.repetition;
      EXPECT_EQ(r.not_searched, 0) << home->name << " " << r.variant << " " << r.repetition;
      EXPECT_GE(r.locations_visited, 20) << home->name;
      ++runs;
      losses += r.localisation_losses;
      recovered += r.recovery_s > 0;
    }
  }
  EXPECT_EQ(runs, 12);
  EXPECT_GT(losses, 0);     // the noise was on...
  EXPECT_GT(recovered, 0);  // ...and recoveries were needed, and timed
}

TEST(LabTest, HomeStudyRunsEachGeneratedHomeOncePerCostFunctionWhateverTheThreads) {
  LabOptions options;
  options.homes = 2;
  options.layouts = {"small", "medium"};
  options.repetitions = 1;
  options.threads = 1;
  auto one = RunExperiment(options);
  ASSERT_TRUE(one.ok()) << one.status().ToString();
  EXPECT_EQ(one->experiment, Experiment::kCostFunctions);
  EXPECT_EQ(one->groups, options.layouts);
  ASSERT_EQ(one->rows.size(), 2u * 2 * 3);
  for (const auto& r : one->rows) {
    EXPECT_TRUE(r.group == "small" || r.group == "medium") << r.group;
    EXPECT_EQ(r.scenario.rfind(r.group + "-", 0), 0u) << r.scenario;
    EXPECT_GT(r.duration_s, 0) << r.scenario;
    EXPECT_GE(r.locations_visited, 1);
    EXPECT_FALSE(r.first_plan.empty());
  }
  // Paired: the three cost functions of one home share the seed; homes differ.
  EXPECT_EQ(one->rows[0].seed, one->rows[2].seed);
  EXPECT_NE(one->rows[0].seed, one->rows[3].seed);
  options.threads = 2;
  auto two = RunExperiment(options);
  ASSERT_TRUE(two.ok());
  EXPECT_EQ(ToCsv(two->rows), ToCsv(one->rows));

  const std::string report = Report(*one, options);
  EXPECT_NE(report.find("## Layout `medium`"), std::string::npos);
  EXPECT_NE(report.find("normal vs quadratic"), std::string::npos);
  seekd::testing::TempDir dir;
  auto plots = WritePlots(*one, dir.path());
  ASSERT_TRUE(plots.ok());
  ASSERT_EQ(plots->size(), 2u);  // one per layout
  EXPECT_EQ(plots->back().filename(), "navigation-medium.png");
  for (const auto& p : *plots) EXPECT_FALSE(cv::imread(p.string()).empty()) << p;
}

TEST(LabTest, AnExportedHomeRunsAsAScenarioFileWithTheSameResult) {
  // The exported files go through the same import as the shared data.
  auto home = StudyHome("small", 3, 9);
  ASSERT_TRUE(home.ok()) << home.status().ToString();
  seekd::testing::TempDir dir;
  auto files = ExportHome(*home, dir.path().string());
  ASSERT_TRUE(files.ok()) << files.status().ToString();
  EXPECT_EQ(files->size(), 5u);
  EXPECT_FALSE(cv::imread((dir.path() / "small-0003.png").string()).empty());
  LabOptions options;
  options.scenarios = dir.path() / "small-0003-scenarios.json";
  options.repetitions = 1;
  options.noise = false;
  auto result = RunExperiment(options);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  ASSERT_EQ(result->rows.size(), 3u);
  for (const auto& r : result->rows) EXPECT_EQ(r.objects_found, r.targets) << r.variant;
}

TEST(LabTest, RefusesAnUnknownLayout) {
  LabOptions options;
  options.homes = 1;
  options.layouts = {"castle"};
  auto result = RunExperiment(options);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(result.status().message().find("castle"), std::string::npos);
}

TEST(LabTest, RefusesAFileThatIsNotAScenarioFile) {
  LabOptions options;
  options.scenarios = ReferenceData("arena.geojson");
  auto result = RunExperiment(options);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace seekd::experiments
