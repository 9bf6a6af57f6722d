// seekd-lab: reruns the paper's experiments in simulation and writes a CSV, a Markdown report
// and box plots. See docs/experiments.md.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "seekd/experiments/category_study.hpp"
#include "seekd/experiments/detection_study.hpp"
#include "seekd/experiments/habit_study.hpp"
#include "seekd/experiments/home_generator.hpp"
#include "seekd/experiments/lab.hpp"
#include "seekd/experiments/photo_study.hpp"
#include "seekd/experiments/planner_study.hpp"
#include "seekd/experiments/shelf_study.hpp"
#include "seekd/experiments/team_study.hpp"
#include "seekd/vision/memory.hpp"

namespace {

int RunDetectionStudy(int frames, const std::string& features, const std::string& images,
                      std::uint64_t seed, const std::string& out,
                      seekd::experiments::DetectionStudyOptions o) {
  o.frames = frames;
  o.seed = seed;
  o.images_dir = images;
  auto kind = seekd::vision::ParseFeatureKind(features);
  if (!kind.ok()) {
    std::cerr << "seekd-lab: " << kind.status().ToString() << "\n";
    return 2;
  }
  o.recogniser.features = *kind;
  auto study = seekd::experiments::RunDetectionStudy(o);
  if (!study.ok()) {
    std::cerr << "seekd-lab: " << study.status().ToString() << "\n";
    return 1;
  }
  const std::filesystem::path dir(out);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "detection.csv") << seekd::experiments::DetectionStudyCsv(*study);
  const std::string report = seekd::experiments::DetectionStudyReport(*study, o);
  std::ofstream(dir / "detection.md") << report;
  const double t = seekd::experiments::ChooseThreshold(study->checks, 0.01);
  const std::string plot = (dir / "detection-curves.png").string();
  if (auto e = seekd::experiments::DrawDetectionCurves(*study, t, plot); !e.empty()) {
    std::cerr << "seekd-lab: " << e << "\n";
    return 1;
  }
  std::cout << report << "\nwrote " << (dir / "detection.csv").string() << ", "
            << (dir / "detection.md").string() << ", " << plot << "\n";
  return 0;
}

int RunPhotoStudy(int frames, const std::string& features, const std::string& images,
                  std::uint64_t seed, const std::string& out,
                  const seekd::vision::RecogniserOptions& recogniser) {
  seekd::experiments::PhotoStudyOptions o;
  o.frames = frames;
  o.seed = seed;
  o.images_dir = images;
  o.recogniser = recogniser;
  o.samples = 6;
  auto kind = seekd::vision::ParseFeatureKind(features);
  if (!kind.ok()) {
    std::cerr << "seekd-lab: " << kind.status().ToString() << "\n";
    return 2;
  }
  o.recogniser.features = *kind;
  auto study = seekd::experiments::RunPhotoStudy(o);
  if (!study.ok()) {
    std::cerr << "seekd-lab: " << study.status().ToString() << "\n";
    return 1;
  }
  const std::filesystem::path dir(out);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "photo.csv") << seekd::experiments::PhotoStudyCsv(*study);
  const std::string report = seekd::experiments::PhotoStudyReport(*study, o);
  std::ofstream(dir / "photo.md") << report;
  std::vector<std::string> wrote{(dir / "photo.csv").string(), (dir / "photo.md").string()};
  for (size_t i = 0; i < study->samples.size(); ++i) {
    wrote.push_back((dir / ("photo-sample-" + std::to_string(i) + ".png")).string());
    cv::imwrite(wrote.back(), study->samples[i]);
  }
  std::cout << report << "\nwrote";
  for (const auto& w : wrote) std::cout << " " << w;
  std::cout << "\n";
  return 0;
}

int RunCategoryStudy(const std::string& images, const std::string& models_dir,
                     const std::string& out) {
  const std::string dir = images + "/categories";
  auto photos = seekd::experiments::LoadCategoryStudy(dir);
  seekd::vision::SsdDecodeOptions decode;
  decode.min_score = 0.2;  // the whole curve
  auto detector =
      seekd::vision::CategoryDetector::Load(models_dir, seekd::vision::OidV4Detector(), decode);
  if (!photos.ok() || !detector.ok()) {
    std::cerr << "seekd-lab: " << (photos.ok() ? detector.status() : photos.status()).ToString()
              << "\n";
    return 1;
  }
  std::vector<seekd::experiments::StudyRun> runs;
  for (const int tiles : {1, 2}) {
    auto outcomes = seekd::experiments::RunCategoryStudy(*photos, dir, **detector, tiles);
    if (!outcomes.ok()) {
      std::cerr << "seekd-lab: " << outcomes.status().ToString() << "\n";
      return 1;
    }
    runs.push_back(
        {tiles == 1 ? "whole frame" : fmt::format("whole frame and {0} x {0} tiles", tiles), tiles,
         std::move(outcomes).value()});
  }
  // The simulator's curve at the threshold chosen on the tuning split, the service's default.
  const double threshold =
      seekd::experiments::ChooseThreshold(seekd::experiments::Split(runs.front().outcomes, false));
  if (std::abs(threshold - seekd::vision::SsdDecodeOptions{}.min_score) > 1e-9) {
    std::cerr << "seekd-lab: the tuning split chose the threshold " << threshold
              << " but the detector's default (SsdDecodeOptions::min_score) is "
              << seekd::vision::SsdDecodeOptions{}.min_score << "\n";
  }
  auto sizes = seekd::experiments::RunSizeStudy(*photos, dir, **detector, threshold);
  if (!sizes.ok()) {
    std::cerr << "seekd-lab: " << sizes.status().ToString() << "\n";
    return 1;
  }
  const auto curve = seekd::experiments::SizeCurve(*sizes);
  const std::filesystem::path out_dir(out);
  std::filesystem::create_directories(out_dir);
  std::ofstream(out_dir / "categories.csv") << seekd::experiments::CategoryStudyCsv(runs);
  const std::string report = seekd::experiments::CategoryStudyReport(runs, curve, threshold);
  std::ofstream(out_dir / "categories.md") << report;
  std::ofstream(out_dir / "category-detector.json")
      << seekd::experiments::DetectorCurveJson(curve, runs.front().outcomes, threshold);
  std::cout << report << "\nwrote " << (out_dir / "categories.csv").string() << " "
            << (out_dir / "categories.md").string() << " "
            << (out_dir / "category-detector.json").string() << "\n";
  return 0;
}

int RunShelfStudy(seekd::experiments::ShelfStudyOptions options, const std::string& out) {
  auto study = seekd::experiments::RunShelfStudy(options);
  if (!study.ok()) {
    std::cerr << "seekd-lab: " << study.status().ToString() << "\n";
    return 1;
  }
  const std::filesystem::path dir(out);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "shelves.csv") << seekd::experiments::ShelfStudyCsv(*study);
  const std::string report = seekd::experiments::ShelfStudyReport(*study, options);
  std::ofstream(dir / "shelves.md") << report;
  std::cout << report << "\nwrote " << out << "/shelves.csv, " << out << "/shelves.md\n";
  return 0;
}

// The team study's searches on simulated robots, on the layouts given.
int RunTeamSimulation(seekd::experiments::TeamSimulationOptions simulate,
                      const seekd::experiments::LabOptions& lab, bool layouts_given,
                      const std::string& out) {
  simulate.seed = lab.seed;
  if (layouts_given) simulate.layouts = lab.layouts;
  auto rows = seekd::experiments::RunTeamSimulation(simulate);
  if (!rows.ok()) {
    std::cerr << "seekd-lab: " << rows.status().ToString() << "\n";
    return 1;
  }
  const std::filesystem::path dir(out);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "team-simulation.csv") << seekd::experiments::TeamSimulationCsv(*rows);
  const std::string report = seekd::experiments::TeamSimulationReport(*rows, simulate);
  std::ofstream(dir / "team-simulation.md") << report;
  std::cout << report << "\nwrote " << out << "/team-simulation.csv, " << out
            << "/team-simulation.md\n";
  return 0;
}

// The team study on the layouts given (small, medium and large unless --layouts says).
int RunTeamStudy(seekd::experiments::TeamStudyOptions team,
                 const seekd::experiments::LabOptions& lab, bool layouts_given,
                 const std::string& out) {
  team.seed = lab.seed;
  if (layouts_given) team.layouts = lab.layouts;
  auto rows = seekd::experiments::RunTeamStudy(team);
  if (!rows.ok()) {
    std::cerr << "seekd-lab: " << rows.status().ToString() << "\n";
    return 1;
  }
  const std::filesystem::path dir(out);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "team.csv") << seekd::experiments::TeamStudyCsv(*rows);
  const std::string report = seekd::experiments::TeamStudyReport(*rows, team);
  std::ofstream(dir / "team.md") << report;
  std::cout << report << "\nwrote " << out << "/team.csv, " << out << "/team.md\n";
  return 0;
}

int RunHabitStudy(int homes, std::uint64_t seed, seekd::experiments::HabitStudyOptions options,
                  const std::string& out) {
  options.homes = homes;
  options.seed = seed;
  auto study = seekd::experiments::RunHabitStudy(options);
  if (!study.ok()) {
    std::cerr << "seekd-lab: " << study.status().ToString() << "\n";
    return 1;
  }
  const std::filesystem::path dir(out);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "habits.csv") << seekd::experiments::HabitStudyCsv(*study);
  const std::string report =
      seekd::experiments::HabitStudyReport(*study, options, (dir / "habits.png").string());
  std::ofstream(dir / "habits.md") << report;
  std::cout << report << "\nwrote " << out << "/habits.csv, " << out << "/habits.md\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"seekd-lab: the paper's experiments in simulation"};
  seekd::experiments::LabOptions options;
  std::string out = "out";
  bool quiet_noise = false;
  auto* scenarios = app.add_option("--scenarios", options.scenarios,
                                   "Scenario file (e.g. data/hallway-scenarios.json)")
                        ->check(CLI::ExistingFile);
  auto* homes = app.add_option("--homes", options.homes,
                               "Instead of a scenario file: experiment 2 on this many generated "
                               "homes per layout")
                    ->check(CLI::Range(1, 100000));
  scenarios->excludes(homes);
  app.add_option("--layouts", options.layouts,
                 "Home layouts for --homes: small, medium, large, hall")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--variants", options.variants,
                 "Cost functions for --homes: normal, weighted, quadratic, expected_time")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--threads", options.threads, "Homes run in parallel (0: one per core)")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  app.add_option("--repetitions", options.repetitions,
                 "Runs per (scenario, variant); default 30, 1 with --homes")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--seed", options.seed, "Base seed")->capture_default_str();
  app.add_option("--out", out, "Folder for runs.csv, report.md and the PNGs")
      ->capture_default_str();
  app.add_flag("--no-noise", quiet_noise, "Turn the simulator's noise off");
  app.add_option("--detection-curve", options.detection_curve,
                 "The coin toss follows this measured detector (e.g. data/category-detector.json, "
                 "written by --category-study) instead of a fixed probability");
  app.add_option("--detector", options.detector,
                 "sim (the simulator's coin toss) or opencv (recognition in rendered frames)")
      ->check(CLI::IsMember({"sim", "opencv"}))
      ->capture_default_str();
  seekd::experiments::ShelfStudyOptions shelves;
  shelves.homes = 0;
  app.add_option("--shelf-study", shelves.homes,
                 "Instead: search generated homes with shelving units, flat and level by level "
                 "(docs/search.md)");
  app.add_option("--shelf-layout", shelves.layout, "With --shelf-study: the homes' layout")
      ->capture_default_str();
  app.add_option("--camera-height", shelves.camera_height_m,
                 "With --shelf-study: the robot's camera height (m)")
      ->capture_default_str();
  app.add_flag("--shelf-noise", shelves.noise,
               "With --shelf-study: the detector misses and raises false alarms");
  int planner_study = 0;
  app.add_option("--planner-study", planner_study,
                 "Instead: score the paper's greedy orders and the expected-time planner on this "
                 "many generated homes (5-14 locations) against the optimum")
      ->check(CLI::Range(1, 100000));
  seekd::experiments::TeamStudyOptions team;
  team.homes = 0;
  app.add_option("--team-study", team.homes,
                 "Instead: plan one search for 1, 2 and 3 robots on this many generated homes per "
                 "layout (--layouts; docs/expected-time.md)")
      ->check(CLI::Range(1, 100000));
  seekd::experiments::TeamSimulationOptions simulate;
  simulate.homes = 0;
  app.add_option("--team-simulate", simulate.homes,
                 "Instead: search the team study's first homes of each layout for real, on 1, 2 "
                 "and 3 simulated robots (docs/search.md)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--team-time-scale", simulate.time_scale,
                 "With --team-simulate: how much faster than real time the robots go")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
  int habit_study = 0;
  seekd::experiments::HabitStudyOptions habits;
  app.add_option("--habit-study", habit_study,
                 "Instead: follow objects with habits through daily searches on this many "
                 "generated homes (annotated, learned, last seen first, oracle)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--searches", habits.searches, "With --habit-study: searches per object")
      ->capture_default_str()
      ->check(CLI::Range(2, 10000));
  app.add_option("--change-at", habits.change_at,
                 "With --habit-study: the habits change before this search (0: never)")
      ->capture_default_str();
  app.add_option("--prior-strength", habits.learning.prior_strength,
                 "With --habit-study: how many searches the annotated categories are worth")
      ->capture_default_str();
  app.add_option("--half-life", habits.learning.half_life_s,
                 "With --habit-study: a past search's weight halves in this many seconds")
      ->capture_default_str();
  app.add_option("--recency", habits.learning.recency,
                 "With --habit-study: the last sighting's share while new")
      ->capture_default_str();
  std::string export_dir;
  app.add_option("--export-homes", export_dir,
                 "With --homes: write each generated home (map, GeoJSON, scenario file, picture) "
                 "into this folder instead of running the study");
  int detection_study = 0;
  int photo_study = 0;
  bool category_study = false;
  std::string models_dir = "models";
  app.add_flag("--category-study", category_study,
               "Instead: run the category detector on the real photos of data/images/categories "
               "with their boxes written down by hand (precision, recall, false positives per "
               "negative photo, against the score threshold)");
  app.add_option("--models-dir", models_dir, "With --category-study: the installed model")
      ->capture_default_str();
  app.add_option("--photo-study", photo_study,
                 "Instead: run the OpenCV detector on this many frames made of real photos: "
                 "objects learnt from one photo and looked for in another (recall, false reports "
                 "per frame, a threshold chosen on a split of its own)")
      ->check(CLI::Range(2, 100000));
  std::string features = "sift", images = "data/images";
  app.add_option("--detection-study", detection_study,
                 "Instead: run the OpenCV detector on this many generated frames (recall, false "
                 "positives, threshold, latency)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--features", features, "With --detection-study: sift, orb or akaze")
      ->capture_default_str();
  app.add_option("--images", images,
                 "Folder with objects/ (and distractors/): the pictures for --detector opencv "
                 "and --detection-study")
      ->capture_default_str();
  seekd::experiments::DetectionStudyOptions study;
  app.add_option("--frame-scale", study.recogniser.frame_scale,
                 "With --detection-study: scale frames by this before finding features")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1.0));
  app.add_option("--reference-scales", study.recogniser.reference_scales,
                 "With --detection-study: scales at which reference features are taken")
      ->delimiter(',');
  app.add_option("--ratio", study.recogniser.ratio, "With --detection-study: ratio test")
      ->capture_default_str();
  app.add_option("--min-inliers", study.recogniser.min_inliers,
                 "With --detection-study: fewest homography inliers for a detection")
      ->capture_default_str();
  app.add_option("--sift-contrast", study.recogniser.sift_contrast,
                 "With --detection-study: SIFT's contrast threshold")
      ->capture_default_str();
  app.add_option("--usac", study.recogniser.usac,
                 "With --detection-study: USAC (true) or classic RANSAC (false) homographies")
      ->capture_default_str();
  app.add_option("--object-width", study.object_width_m,
                 "With --detection-study: the pictures' width on the furniture (m)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  seekd::vision::KeepFrameBuffers();
  options.images = images;
  if (category_study) return RunCategoryStudy(images, models_dir, out);
  if (photo_study > 0) {
    return RunPhotoStudy(photo_study, features, images, options.seed, out, study.recogniser);
  }
  if (detection_study > 0) {
    return RunDetectionStudy(detection_study, features, images, options.seed, out, study);
  }
  if (habit_study > 0) return RunHabitStudy(habit_study, options.seed, habits, out);
  if (shelves.homes > 0) {
    shelves.seed = options.seed;
    return RunShelfStudy(shelves, out);
  }
  if (team.homes > 0) return RunTeamStudy(team, options, app.count("--layouts") > 0, out);
  if (simulate.homes > 0) {
    return RunTeamSimulation(simulate, options, app.count("--layouts") > 0, out);
  }
  if (planner_study > 0) {
    seekd::experiments::PlannerStudyOptions study_options;
    study_options.homes = planner_study;
    study_options.seed = options.seed;
    auto study = seekd::experiments::RunPlannerStudy(study_options);
    if (!study.ok()) {
      std::cerr << "seekd-lab: " << study.status().ToString() << "\n";
      return 1;
    }
    std::filesystem::create_directories(out);
    std::ofstream(std::filesystem::path(out) / "planners.csv")
        << seekd::experiments::PlannerStudyCsv(*study);
    const std::string report = seekd::experiments::PlannerStudyReport(*study, study_options);
    std::ofstream(std::filesystem::path(out) / "planners.md") << report;
    std::cout << report << "\nwrote " << out << "/planners.csv, " << out << "/planners.md\n";
    return 0;
  }
  if (options.homes == 0 && options.scenarios.empty()) {
    std::cerr << "seekd-lab: give --scenarios FILE or --homes N (see --help)\n";
    return 2;
  }
  // A home study runs each home once per cost function unless told otherwise.
  if (options.homes > 0 && app.count("--repetitions") == 0) options.repetitions = 1;
  options.noise = !quiet_noise;
  spdlog::set_level(std::getenv("SEEKD_LAB_LOG") ? spdlog::level::info : spdlog::level::err);

  if (!export_dir.empty()) {
    if (options.homes == 0) {
      std::cerr << "seekd-lab: --export-homes needs --homes N\n";
      return 2;
    }
    for (const auto& layout : options.layouts) {
      for (int i = 0; i < options.homes; ++i) {
        auto home = seekd::experiments::StudyHome(layout, i, options.seed);
        if (!home.ok()) {
          std::cerr << "seekd-lab: " << home.status().ToString() << "\n";
          return 1;
        }
        auto files = seekd::experiments::ExportHome(*home, export_dir);
        if (!files.ok()) {
          std::cerr << "seekd-lab: " << files.status().ToString() << "\n";
          return 1;
        }
        std::cout << home->name << ": " << home->locations.size() << " locations, targets";
        for (const auto& t : home->targets) std::cout << " " << t;
        std::cout << " -> " << export_dir << "/" << home->name << "-scenarios.json\n";
      }
    }
    return 0;
  }
  auto result = seekd::experiments::RunExperiment(options);
  if (!result.ok()) {
    std::cerr << "seekd-lab: " << result.status().ToString() << "\n";
    return 1;
  }
  std::filesystem::create_directories(out);
  std::ofstream(std::filesystem::path(out) / "runs.csv") << seekd::experiments::ToCsv(result->rows);
  const std::string report = seekd::experiments::Report(*result, options);
  std::ofstream(std::filesystem::path(out) / "report.md") << report;
  auto plots = seekd::experiments::WritePlots(*result, out);
  if (!plots.ok()) {
    std::cerr << "seekd-lab: " << plots.status().ToString() << "\n";
    return 1;
  }
  std::cout << report << "\nwrote " << out << "/runs.csv, " << out << "/report.md";
  for (const auto& p : *plots) std::cout << ", " << p.string();
  std::cout << "\n";
  return 0;
}
