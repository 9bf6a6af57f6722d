#pragma once
// seekctl where: where an object was last seen and how likely each place is now, from seekd's
// memory of past searches (ObjectService.WhereIs); no robot moves.

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

namespace seekd::client {

// Adds `where OBJECT [--map MAP]` to `app`.
void RegisterWhereCommand(CLI::App& app, std::function<std::shared_ptr<grpc::Channel>()> channel,
                          const std::string& server, const double& timeout_s,
                          std::function<int()>& command);

// "just now", "5 min ago", "2 h ago", "3 days ago".
std::string Ago(double seconds);

}  // namespace seekd::client
