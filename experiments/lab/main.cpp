// seekd-lab: reruns the paper's experiments in simulation and writes a CSV, a Markdown report
// and box plots. See docs/experiments.md.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "seekd/experiments/lab.hpp"

int main(int argc, char** argv) {
  CLI::App app{"seekd-lab: the paper's experiments in simulation"};
  seekd::experiments::LabOptions options;
  std::string out = "out";
  bool quiet_noise = false;
  app.add_option("--scenarios", options.scenarios,
                 "Scenario file (e.g. ../shared/data/hallway-scenarios.json)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--repetitions", options.repetitions, "Runs per (scenario, variant)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--seed", options.seed, "Base seed")->capture_default_str();
  app.add_option("--out", out, "Folder for runs.csv, report.md and the PNGs")
      ->capture_default_str();
  app.add_flag("--no-noise", quiet_noise, "Turn the simulator's noise off");
  CLI11_PARSE(app, argc, argv);
  options.noise = !quiet_noise;
  spdlog::set_level(std::getenv("SEEKD_LAB_LOG") ? spdlog::level::info : spdlog::level::err);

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
