#pragma once
// seekctl's picture commands: objects' reference images and detections' photos.

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

namespace seekd::client {

// Adds `object image add|list|delete` under `object` and `search photo` under `search`.
void RegisterImageCommands(CLI::App& object, CLI::App& search,
                           std::function<std::shared_ptr<grpc::Channel>()> channel,
                           const std::string& server, const double& timeout_s,
                           std::function<int()>& command);

}  // namespace seekd::client
