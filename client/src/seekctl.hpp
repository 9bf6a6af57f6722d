#pragma once
// seekctl's commands. Each prints readable tables on success, or the server's message on
// stderr and a non-zero exit code on failure.

#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <grpcpp/grpcpp.h>

namespace seekd::client {

class Seekctl {
 public:
  // Adds every subcommand and flag to `app`.
  void Register(CLI::App& app);
  // Runs the chosen command; returns the process exit code.
  int Run();

 private:
  std::shared_ptr<grpc::Channel> Channel();

  std::string server_ = "localhost:50051";
  double timeout_s_ = 30;
  std::function<int()> command_;

  // Arguments shared by the subcommands.
  std::string name_, file_, image_, map_, id_, object_, category_, location_, output_;
  bool force_ = false, replace_ = false;
};

}  // namespace seekd::client
