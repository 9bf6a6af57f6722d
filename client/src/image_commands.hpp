#pragma once
// seekctl's picture commands: objects' reference images, detections' photos, the map.

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

namespace seekd::client {

// Adds `map render` under `map`, `object image add|list|delete` under `object` and
// `search photo` under `search`.
void RegisterImageCommands(CLI::App& map, CLI::App& object, CLI::App& search,
                           std::function<std::shared_ptr<grpc::Channel>()> channel,
                           const std::string& server, const double& timeout_s,
                           std::function<int()>& command);

}  // namespace seekd::client
