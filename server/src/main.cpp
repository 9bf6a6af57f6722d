// seekd: the object-search server; `seekd token create` makes an access token offline.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <thread>

#include "seekd/core/log.hpp"
#include "seekd/server/auth.hpp"
#include "seekd/server/config.hpp"
#include "seekd/server/server.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/vision/memory.hpp"

namespace {

constexpr const char* kDefaultHttp = "127.0.0.1:8080";

struct Flags {
  std::string listen, db, config_path, log_level, log_format, models_dir;
  std::optional<std::string> http_listen;
  std::string tls_cert, tls_key, tls_client_ca, anonymous;
  bool insecure_allow_anonymous = false;
};

void AddServerFlags(CLI::App& app, Flags& f) {
  app.add_option("--listen", f.listen,
                 "Address to serve gRPC on, host:port (default 127.0.0.1:50051; "
                 "port 0 picks a free port)");
  app.add_option("--http-listen", f.http_listen,
                 std::string("Address for the web app and the JSON API, host:port (default ") +
                     kDefaultHttp + "; port 0 picks a free port; '' turns it off)");
  app.add_option("--db", f.db, "SQLite database file (default var/seekd.db)");
  app.add_option("--models-dir", f.models_dir,
                 "Where scripts/install-models.sh put the category detector's model (default "
                 "models)");
  app.add_option(
      "--config", f.config_path,
      "YAML configuration file (keys: listen, http_listen, db, db_max_mb, log_level, log_format, "
      "models_dir, photo_retention_days, photo_role, robots, tls_cert, tls_key, "
      "tls_client_ca, anonymous, insecure_allow_anonymous)");
  app.add_option("--log-level", f.log_level, "trace, debug, info, warn, error (default info)");
  app.add_option("--log-format", f.log_format,
                 "text (default), or json: one object a line with time, level, message, search, "
                 "method and caller, for log shippers");
  app.add_option("--tls-cert", f.tls_cert, "Server certificate chain (PEM)");
  app.add_option("--tls-key", f.tls_key, "Server private key (PEM)");
  app.add_option("--tls-client-ca", f.tls_client_ca,
                 "CA whose certificates clients must present (mutual TLS)");
  app.add_option("--anonymous", f.anonymous,
                 "Role of callers without a token: none (default), viewer, operator, admin; "
                 "loopback addresses only");
  app.add_flag("--insecure-allow-anonymous", f.insecure_allow_anonymous,
               "Allow a non-loopback address without TLS (no access control at all) or with "
               "anonymous callers");
}

// The configuration file first, the flags over it. Exit code 2 and a message when invalid.
int BuildOptions(const Flags& f, seekd::server::ServerOptions& options, std::string& level,
                 std::string& log_format) {
  seekd::server::FileConfig config;
  if (!f.config_path.empty()) {
    auto loaded = seekd::server::LoadConfig(f.config_path);
    if (!loaded.ok()) {
      std::cerr << "seekd: " << loaded.status().message() << "\n";
      return 2;
    }
    config = std::move(loaded).value();
  }
  auto pick = [](const std::string& flag, const std::optional<std::string>& file) {
    return !flag.empty() ? flag : file.value_or("");
  };
  options.listen = pick(f.listen, config.listen.value_or(options.listen));
  options.http_listen = f.http_listen.value_or(config.http_listen.value_or(kDefaultHttp));
  options.db_path = pick(f.db, config.db.value_or(options.db_path.string()));
  options.models_dir = pick(f.models_dir, config.models_dir.value_or(options.models_dir.string()));
  options.photo_retention_days = config.photo_retention_days.value_or(options.photo_retention_days);
  if (config.photo_role) options.photo_role = *seekd::server::ParseRole(*config.photo_role);
  if (config.db_max_mb)
    options.db_max_bytes = static_cast<std::int64_t>(*config.db_max_mb * (1 << 20));
  level = pick(f.log_level, config.log_level.value_or("info"));
  log_format = pick(f.log_format, config.log_format.value_or("text"));
  options.robots = config.robots;
  options.tls_cert = pick(f.tls_cert, config.tls_cert);
  options.tls_key = pick(f.tls_key, config.tls_key);
  options.tls_client_ca = pick(f.tls_client_ca, config.tls_client_ca);
  const std::string anonymous = pick(f.anonymous, config.anonymous);
  if (!anonymous.empty() && anonymous != "none") {
    options.anonymous = seekd::server::ParseRole(anonymous);
    if (!options.anonymous) {
      std::cerr << "seekd: --anonymous must be none, viewer, operator or admin\n";
      return 2;
    }
  }
  options.insecure_allow_anonymous =
      f.insecure_allow_anonymous || config.insecure_allow_anonymous.value_or(false);
  return 0;
}

// `seekd token create`: the first admin token, made without a running server.
int CreateTokenOffline(const std::string& db_path, const std::string& name,
                       const std::string& role_name) {
  const auto role = seekd::server::ParseRole(role_name);
  if (!role) {
    std::cerr << "seekd: --role must be viewer, operator or admin\n";
    return 2;
  }
  spdlog::set_level(spdlog::level::warn);  // stdout carries the token alone
  auto db = seekd::storage::Database::Open(db_path, seekd::storage::SeekdMigrations());
  if (!db.ok()) {
    std::cerr << "seekd: " << db.status().message() << "\n";
    return 1;
  }
  auto made = seekd::server::CreateToken(**db, name, *role);
  if (!made.ok()) {
    std::cerr << "seekd: " << made.status().message() << "\n";
    return 1;
  }
  std::cerr << "token " << made->record.id << " '" << name << "' (" << role_name
            << "); it is shown only now, keep it safe. A running seekd sees it after a restart.\n";
  std::cout << made->bearer << "\n";
  return 0;
}

int Serve(const seekd::server::ServerOptions& options) {
  // Signals are taken by one thread with sigwait; every other thread has them blocked.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto server = seekd::server::Server::Start(options);
  if (!server.ok()) {
    SPDLOG_ERROR("seekd cannot start: {}", server.status().message());
    return 1;
  }
  std::thread waiter([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    SPDLOG_INFO("seekd received {}, shutting down", signal == SIGINT ? "SIGINT" : "SIGTERM");
    (*server)->Shutdown();
  });
  (*server)->Wait();
  waiter.join();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"seekd: object-search service for home-assistance robots"};
  Flags flags;
  AddServerFlags(app, flags);
  auto* token = app.add_subcommand("token", "Manage access tokens offline");
  auto* create = token->add_subcommand("create", "Make a token and print it (once)");
  std::string token_db = "var/seekd.db", token_name, token_role;
  create->add_option("--db", token_db, "SQLite database file")->capture_default_str();
  create->add_option("--name", token_name, "Who or what the token is for")->required();
  create->add_option("--role", token_role, "viewer, operator or admin")->required();
  token->require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  if (create->parsed()) return CreateTokenOffline(token_db, token_name, token_role);
  seekd::vision::KeepFrameBuffers();

  seekd::server::ServerOptions options;
  std::string level, log_format;
  if (int rc = BuildOptions(flags, options, level, log_format); rc != 0) return rc;
  seekd::log::Format format;
  if (!seekd::log::ParseFormat(log_format, format)) {
    std::cerr << "seekd: --log-format must be text or json, not '" << log_format << "'\n";
    return 2;
  }
  const auto parsed_level = spdlog::level::from_str(level);
  if (parsed_level == spdlog::level::off && level != "off") {
    std::cerr << "seekd: unknown log level '" << level << "'\n";
    return 2;
  }
  spdlog::set_level(parsed_level);
  seekd::log::UseFormat(format);
  return Serve(options);
}
