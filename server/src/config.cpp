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

Result<double> ParseRetentionDays(const YAML::Node& node) {
  double days = -1;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, days) ||
      !(days >= 0 && days <= 3650)) {
    return Status::InvalidArgument(
        "'photo_retention_days' must be a number of days from 0 (keep every photo) to 3650");
  }
  return days;
}

Result<bool> ParseAllowAnonymous(const YAML::Node& node) {
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value))
    return Status::InvalidArgument("'insecure_allow_anonymous' must be true or false");
  return value;
}

// The keys whose value is one string, or nullptr for a key that is not one of them.
std::optional<std::string>* StringField(FileConfig& config, const std::string& key) {
  const std::pair<const char*, std::optional<std::string> FileConfig::*> fields[] = {
      {"listen", &FileConfig::listen},
      {"http_listen", &FileConfig::http_listen},
      {"db", &FileConfig::db},
      {"log_level", &FileConfig::log_level},
      {"log_format", &FileConfig::log_format},
      {"models_dir", &FileConfig::models_dir},
      {"photo_role", &FileConfig::photo_role},
      {"tls_cert", &FileConfig::tls_cert},
      {"tls_key", &FileConfig::tls_key},
      {"tls_client_ca", &FileConfig::tls_client_ca},
      {"anonymous", &FileConfig::anonymous}};
  for (const auto& [name, member] : fields) {
    if (key == name) return &(config.*member);
  }
  return nullptr;
}

// One top-level key and its value into `config`.
Status ParseEntry(const std::string& key, const YAML::Node& value, FileConfig& config) {
  if (key == "robots") {
    SEEKD_ASSIGN_OR_RETURN(config.robots, ParseRobots(value));
  } else if (key == "db_max_mb") {
    SEEKD_ASSIGN_OR_RETURN(config.db_max_mb, ParseSizeCap(value));
  } else if (key == "photo_retention_days") {
    SEEKD_ASSIGN_OR_RETURN(config.photo_retention_days, ParseRetentionDays(value));
  } else if (key == "insecure_allow_anonymous") {
    SEEKD_ASSIGN_OR_RETURN(config.insecure_allow_anonymous, ParseAllowAnonymous(value));
  } else if (auto* field = StringField(config, key)) {
    if (!value.IsScalar()) return Status::InvalidArgument("'" + key + "' must be a string");
    *field = value.as<std::string>();
  } else {
    return Status::InvalidArgument(
        "unknown key " + Quoted(key) +
        " (known: listen, http_listen, db, db_max_mb, log_level, log_format, models_dir, "
        "photo_retention_days, "
        "photo_role, robots, tls_cert, tls_key, tls_client_ca, anonymous, "
        "insecure_allow_anonymous)");
  }
  return Status::Ok();
}

Result<FileConfig> ParseConfigNode(const YAML::Node& root, const std::string& origin) {
  FileConfig config;
  if (root.IsNull()) return config;
  if (!root.IsMap()) return Status::InvalidArgument(origin + " must be a YAML mapping");
  for (const auto& entry : root) {
    if (!entry.first.IsScalar()) return Status::InvalidArgument(origin + ": a key is not a name");
    const std::string key = entry.first.as<std::string>();
    SEEKD_RETURN_IF_ERROR(ParseEntry(key, entry.second, config).WithPrefix(origin));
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
