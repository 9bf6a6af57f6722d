#pragma once
// seekctl's search and robot commands.

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

namespace seekd::client {

// Adds `search start|watch|list|show|cancel` and `robot list|show` to `app`. `channel` and
// `timeout_s` are read when a command runs; the chosen command is stored in `command`.
void RegisterSearchCommands(CLI::App& app, std::function<std::shared_ptr<grpc::Channel>()> channel,
                            const std::string& server, const double& timeout_s,
                            std::function<int()>& command);

}  // namespace seekd::client
