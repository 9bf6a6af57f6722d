#include "seekd/server/config.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "seekd/server/auth.hpp"

namespace seekd::server {
namespace {

Result<double> ParseSizeCap(const YAML::Node& node) {
  double mb = 0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, mb) || !(mb >= 1 && mb <= 1e7)) {
    return Status::InvalidArgument("'db_max_mb' must be a number of MiB from 1 to 10000000");
  }
  return mb;
}

Result<FileConfig> ParseConfigNode(const YAML::Node& root, const std::string& origin) {
  FileConfig config;
  if (root.IsNull()) return config;
  if (!root.IsMap()) return Status::InvalidArgument(origin + " must be a YAML mapping");
  for (const auto& entry : root) {
    if (!entry.first.IsScalar()) return Status::InvalidArgument(origin + ": a key is not a name");
    const std::string key = entry.first.as<std::string>();
    if (key == "robots") {
      auto robots = ParseRobots(entry.second);
      if (!robots.ok()) return robots.status().WithPrefix(origin);
      config.robots = std::move(robots).value();
      continue;
    }
    if (key == "db_max_mb") {
      auto cap = ParseSizeCap(entry.second);
      if (!cap.ok()) return cap.status().WithPrefix(origin);
      config.db_max_mb = *cap;
      continue;
    }
    if (key == "photo_retention_days") {
      double days = -1;
      if (!entry.second.IsScalar() || !YAML::convert<double>::decode(entry.second, days) ||
          !(days >= 0 && days <= 3650)) {
        return Status::InvalidArgument(origin +
                                       ": 'photo_retention_days' must be a number of days from 0 "
                                       "(keep every photo) to 3650");
      }
      config.photo_retention_days = days;
      continue;
    }
    if (key == "insecure_allow_anonymous") {
      bool value = false;
      if (!entry.second.IsScalar() || !YAML::convert<bool>::decode(entry.second, value))
        return Status::InvalidArgument(origin +
                                       ": 'insecure_allow_anonymous' must be true or false");
      config.insecure_allow_anonymous = value;
      continue;
    }
    std::optional<std::string>* field = nullptr;
    if (key == "listen")
      field = &config.listen;
    else if (key == "http_listen")
      field = &config.http_listen;
    else if (key == "db")
      field = &config.db;
    else if (key == "log_level")
      field = &config.log_level;
    else if (key == "models_dir")
      field = &config.models_dir;
    else if (key == "photo_role")
      field = &config.photo_role;
    else if (key == "tls_cert")
      field = &config.tls_cert;
    else if (key == "tls_key")
      field = &config.tls_key;
    else if (key == "tls_client_ca")
      field = &config.tls_client_ca;
    else if (key == "anonymous")
      field = &config.anonymous;
    else {
      return Status::InvalidArgument(
          origin + ": unknown key " + Quoted(key) +
          " (known: listen, http_listen, db, db_max_mb, log_level, models_dir, photo_retention_days, "
          "photo_role, robots, tls_cert, tls_key, tls_client_ca, anonymous, "
          "insecure_allow_anonymous)");
    }
    if (!entry.second.IsScalar()) {
      return Status::InvalidArgument(origin + ": '" + key + "' must be a string");
    }
    *field = entry.second.as<std::string>();
  }
  if (config.photo_role && !ParseRole(*config.photo_role)) {
    return Status::InvalidArgument(origin + ": 'photo_role' must be viewer, operator or admin");
  }
  if (config.anonymous && *config.anonymous != "none" && !ParseRole(*config.anonymous)) {
    return Status::InvalidArgument(origin +
                                   ": 'anonymous' must be none, viewer, operator or admin");
  }
  return config;
}

}  // namespace

Result<FileConfig> ParseConfig(std::string_view text, const std::string& origin) {
  try {
    return ParseConfigNode(YAML::Load(std::string(text)), origin);
  } catch (const YAML::Exception& e) {
    return Status::InvalidArgument(origin + " does not parse: " + e.what());
  }
}

Result<FileConfig> LoadConfig(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::exists(path) || !in) {
    return Status::NotFound("config file '" + path.string() + "' does not exist");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseConfig(text.str(), "config file '" + path.string() + "'");
}

}  // namespace seekd::server
