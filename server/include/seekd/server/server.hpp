#pragma once
// The seekd gRPC server: storage, services, reflection and health in one object.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "seekd/core/clock.hpp"
#include "seekd/core/status.hpp"
#include "seekd/server/grpc_settings.hpp"
#include "seekd/maps/occupancy_grid.hpp"
#include "seekd/server/auth.hpp"
#include "seekd/server/robots.hpp"

namespace seekd::server {

struct ServerOptions {
  // host:port; port 0 picks a free one (see Server::port()).
  std::string listen = "127.0.0.1:50051";
  std::filesystem::path db_path = "var/seekd.db";
  // Cap on the database's size, bytes (0: none). Reaching it acts as a full disk does.
  std::int64_t db_max_bytes = 0;
  maps::ImportLimits import_limits;
  // Largest request the server accepts, bytes (a map image travels in one message).
  int max_message_bytes = kDefaultMaxMessageBytes;
  // Robots from the configuration file.
  std::vector<RobotConfig> robots;
  // Where scripts/install-models.sh put the category detector's model (detector category and
  // combined read it).
  std::filesystem::path models_dir = "models";
  // Adds ready-made robots (tests hand in mock adapters here).
  std::function<Status(RobotRegistry&)> add_robots;

  // Access (docs/security.md). TLS from PEM files: certificate and key together; with a client
  // CA, clients must present a certificate it signed (mutual TLS).
  std::filesystem::path tls_cert;
  std::filesystem::path tls_key;
  std::filesystem::path tls_client_ca;
  // The role of a caller without a token; nullopt: every call but health needs one. Allowed on
  // a loopback address only, unless insecure_allow_anonymous.
  std::optional<Role> anonymous;
  // Serve a non-loopback address without TLS (then with no token check at all: every caller is
  // admin) or with anonymous access. Logged as a warning at every start.
  bool insecure_allow_anonymous = false;
  // The web app and the JSON API (docs/web.md), host:port; empty: off. The same TLS files,
  // tokens and loopback rule as the gRPC port.
  std::string http_listen;
  // An idle event stream gets a comment this often (HttpOptions::heartbeat).
  std::chrono::milliseconds http_heartbeat{15000};
  // Failed authentications per minute past which bad tokens are refused unchecked.
  int auth_failures_per_minute = 10;
  // Detection photos are deleted after this many days (0: kept); the least role that may see
  // them (GetDetectionImage).
  double photo_retention_days = 30;
  Role photo_role = Role::kViewer;
  // Unix seconds: dates photos and what searches remember (null: the system's clock).
  Clock::Ptr calendar;
};

class Server {
 public:
  // Opens the database (applying migrations), registers the services and starts listening.
  // UNAVAILABLE when the database cannot be opened or the address cannot be bound.
  [[nodiscard]] static Result<std::unique_ptr<Server>> Start(const ServerOptions& options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // The port bound, useful with port 0.
  int port() const;
  // The HTTP port bound; 0 when HTTP is off.
  int http_port() const;
  // Stops accepting calls, lets in-flight calls finish until the deadline, then closes the
  // database. Safe to call more than once.
  void Shutdown(std::chrono::milliseconds grace = std::chrono::seconds(5));
  // Blocks until Shutdown.
  void Wait();

 private:
  struct Impl;
  explicit Server(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace seekd::server
