#include "seekd/server/config.hpp"

#include <yaml-cpp/yaml.h>

namespace seekd::server {
namespace {

Result<double> ParseSizeCap(const YAML::Node& node) {
  double mb = 0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, mb) || !(mb >= 1 && mb <= 1e7)) {
    return Status::InvalidArgument("'db_max_mb' must be a number of MiB from 1 to 10000000");
  }
  return mb;
}

}  // namespace

Result<FileConfig> LoadConfig(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    return Status::NotFound("config file '" + path.string() + "' does not exist");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    return Status::InvalidArgument("config file '" + path.string() +
                                   "' does not parse: " + e.what());
  }
  FileConfig config;
  if (root.IsNull()) return config;
  if (!root.IsMap()) {
    return Status::InvalidArgument("config file '" + path.string() + "' must be a YAML mapping");
  }
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (key == "robots") {
      auto robots = ParseRobots(entry.second);
      if (!robots.ok()) return robots.status().WithPrefix("config file '" + path.string() + "'");
      config.robots = std::move(robots).value();
      continue;
    }
    if (key == "db_max_mb") {
      auto cap = ParseSizeCap(entry.second);
      if (!cap.ok()) return cap.status().WithPrefix("config file '" + path.string() + "'");
      config.db_max_mb = *cap;
      continue;
    }
    std::optional<std::string>* field = nullptr;
    if (key == "listen")
      field = &config.listen;
    else if (key == "db")
      field = &config.db;
    else if (key == "log_level")
      field = &config.log_level;
    else {
      return Status::InvalidArgument("config file '" + path.string() + "': unknown key '" + key +
                                     "' (known: listen, db, db_max_mb, log_level, robots)");
    }
    if (!entry.second.IsScalar()) {
      return Status::InvalidArgument("config file '" + path.string() + "': '" + key +
                                     "' must be a string");
    }
    *field = entry.second.as<std::string>();
  }
  return config;
}

}  // namespace seekd::server
