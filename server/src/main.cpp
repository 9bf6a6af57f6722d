// seekd: the object-search server.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "seekd/server/config.hpp"
#include "seekd/server/server.hpp"

int main(int argc, char** argv) {
  CLI::App app{"seekd: object-search service for home-assistance robots"};
  std::string listen;
  std::string db;
  std::string config_path;
  std::string log_level;
  app.add_option("--listen", listen,
                 "Address to serve gRPC on, host:port (default 127.0.0.1:50051; "
                 "port 0 picks a free port)");
  app.add_option("--db", db, "SQLite database file (default var/seekd.db)");
  app.add_option("--config", config_path,
                 "YAML configuration file (keys: listen, db, log_level, robots)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error (default info)");
  CLI11_PARSE(app, argc, argv);

  seekd::server::ServerOptions options;
  std::string level = "info";
  if (!config_path.empty()) {
    auto config = seekd::server::LoadConfig(config_path);
    if (!config.ok()) {
      std::cerr << "seekd: " << config.status().message() << "\n";
      return 2;
    }
    if (config->listen) options.listen = *config->listen;
    if (config->db) options.db_path = *config->db;
    if (config->db_max_mb)
      options.db_max_bytes = static_cast<std::int64_t>(*config->db_max_mb * (1 << 20));
    if (config->log_level) level = *config->log_level;
    options.robots = config->robots;
  }
  if (!listen.empty()) options.listen = listen;
  if (!db.empty()) options.db_path = db;
  if (!log_level.empty()) level = log_level;
  const auto parsed_level = spdlog::level::from_str(level);
  if (parsed_level == spdlog::level::off && level != "off") {
    std::cerr << "seekd: unknown log level '" << level << "'\n";
    return 2;
  }
  spdlog::set_level(parsed_level);
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");

  // Signals are taken by one thread with sigwait; every other thread has them blocked.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto server = seekd::server::Server::Start(options);
  if (!server.ok()) {
    spdlog::error("seekd cannot start: {}", server.status().message());
    return 1;
  }
  std::thread waiter([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    spdlog::info("seekd received {}, shutting down", signal == SIGINT ? "SIGINT" : "SIGTERM");
    (*server)->Shutdown();
  });
  (*server)->Wait();
  waiter.join();
  return 0;
}
