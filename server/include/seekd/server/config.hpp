#pragma once
// seekd's configuration file (YAML). Command-line flags override what it sets.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/server/robots.hpp"

namespace seekd::server {

struct FileConfig {
  std::optional<std::string> listen;
  std::optional<std::string> http_listen;  // "" turns HTTP off
  std::optional<std::string> db;
  std::optional<double> db_max_mb;  // cap on the database's size, MiB
  std::optional<std::string> log_level;
  std::optional<std::string> log_format;  // text or json
  std::optional<std::string> models_dir;
  std::optional<double> photo_retention_days;  // 0: photos are kept
  std::optional<std::string> photo_role;        // viewer, operator or admin
  std::vector<RobotConfig> robots;
  // Access (docs/security.md): PEM files, and the role of callers without a token ("none" is
  // stored as an empty string: a token is required).
  std::optional<std::string> tls_cert;
  std::optional<std::string> tls_key;
  std::optional<std::string> tls_client_ca;
  std::optional<std::string> anonymous;
  std::optional<bool> insecure_allow_anonymous;
};

// INVALID_ARGUMENT for a file that does not parse or has a key seekd does not know; NOT_FOUND
// when the file is missing.
[[nodiscard]] Result<FileConfig> LoadConfig(const std::filesystem::path& path);
// The same from text; `origin` names it in messages ("config file 'x.yaml'").
[[nodiscard]] Result<FileConfig> ParseConfig(std::string_view text, const std::string& origin);

}  // namespace seekd::server
