#pragma once
// seekctl's commands. Each prints readable tables on success, or the server's message on
// stderr and a non-zero exit code on failure.

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "access.hpp"
#include "seekd/v1/locations.pb.h"
#include "seekd/v1/search.pb.h"

namespace seekd::client {

class Seekctl {
 public:
  // Adds every subcommand and flag to `app`.
  void Register(CLI::App& app);
  // Runs the chosen command; returns the process exit code.
  int Run();

 private:
  // The subcommands by noun; each command is a method, bound to its subcommand by Bind().
  CLI::App& AddMapCommands(CLI::App& app);
  void AddLocationCommands(CLI::App& app);
  CLI::App& AddObjectCommands(CLI::App& app);
  void AddPlanCommand(CLI::App& app);
  void AddPriorCommands(CLI::App& app);
  void Bind(CLI::App& subcommand, int (Seekctl::*command)());

  int ImportMap();
  int ListMaps();
  int ShowMap();
  int DeleteMap();
  int ImportLocations();
  int ExportLocations();
  int ListLocations();
  int ShowLocation();
  int DeleteLocation();
  int ListObjects();
  int CreateObject();
  int SetObjectCategories();
  int Plan();
  v1::PlanSearchRequest PlanRequest() const;
  void PrintPlan(const v1::SearchPlan& plan) const;
  int DrawPlanPng(const v1::PlanSearchRequest& request, const v1::SearchPlan& plan);
  int SetPrior();
  int ListPriors();

  std::shared_ptr<grpc::Channel> Channel();
  std::unique_ptr<grpc::ClientContext> Context() const;
  // Every location of a map, through all pages.
  grpc::Status ListAllLocations(const std::string& map, std::vector<v1::Location>* out);

  std::string server_ = "localhost:50051";
  AccessOptions access_;
  double timeout_s_ = 30;
  std::function<int()> command_;

  // Arguments shared by the subcommands.
  std::string name_, file_, image_, map_, id_, object_, category_, location_, output_;
  bool force_ = false, replace_ = false;
  std::vector<std::string> objects_;
  std::vector<std::string> plan_robots_;  // plan --robot
  std::vector<std::string> categories_;
  std::vector<double> start_, band_;
  std::string cost_ = "normal", distance_ = "euclidean", nearest_by_ = "euclidean";
  double radius_ = 0, speed_ = 0, weight_ = 0, budget_s_ = 0;
  std::string strategy_ = "step-by-step";
  std::uint64_t seed_ = 0;
};

}  // namespace seekd::client
