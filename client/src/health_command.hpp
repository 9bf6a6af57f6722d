#pragma once
// seekctl health: asks seekd's standard gRPC health service (grpc.health.v1.Health/Check).

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

namespace seekd::client {

// Adds `health [--service NAME]` to `app`. The command prints the serving status and exits 0
// only when it is SERVING: 1 for any other status or error, 3 when seekd cannot be reached.
// This is what container and service-manager health checks call.
void RegisterHealthCommand(CLI::App& app, std::function<std::shared_ptr<grpc::Channel>()> channel,
                           const std::string& server, const double& timeout_s,
                           std::function<int()>& command);

}  // namespace seekd::client
