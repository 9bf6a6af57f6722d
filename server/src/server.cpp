#include "seekd/server/server.hpp"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "http_gateway.hpp"
#include "seekd/core/address.hpp"
#include "seekd/server/grpc_settings.hpp"
#include "seekd/server/instance_lock.hpp"
#include "seekd/server/photo_retention.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/storage/search_repository.hpp"
#include "services.hpp"
#include "status_guard.hpp"

namespace seekd::server {

struct Server::Impl {
  std::unique_ptr<InstanceLock> lock;  // released last, after the database is closed
  std::unique_ptr<storage::Database> db;
  // Declared before what counts into it (the event log, the executor, the interceptors), so that
  // it outlives them.
  std::unique_ptr<Metrics> metrics;
  std::unique_ptr<MapServiceImpl> maps;
  std::unique_ptr<LocationServiceImpl> locations;
  std::unique_ptr<ObjectModels> models;
  Clock::Ptr calendar;  // dates photos and the memory of searches
  std::unique_ptr<PhotoRetention> retention;
  std::unique_ptr<ObjectServiceImpl> objects;
  std::unique_ptr<CostmapCache> costmaps;
  std::unique_ptr<RobotRegistry> robots;
  std::unique_ptr<EventLog> events;
  std::unique_ptr<SearchExecutor> executor;
  std::unique_ptr<SearchServiceImpl> searches;
  std::unique_ptr<RobotServiceImpl> robot_service;
  std::unique_ptr<TokenRegistry> tokens;
  std::unique_ptr<TokenServiceImpl> token_service;
  std::unique_ptr<OperationsServiceImpl> operations;
  std::unique_ptr<grpc::Server> grpc_server;
  std::unique_ptr<WatchStreams> watch_streams;  // stopped after the server's shutdown
  std::shared_ptr<AuthProcessor> auth;          // null: no access control at all
  std::unique_ptr<HttpGateway> http;
  int port = 0;
  std::once_flag shutdown_once;

  // The start, in its order: the database, the services over it, the listening ports.
  Status OpenStorage(const ServerOptions& options);
  Status MakeServices(const ServerOptions& options);
  Status Listen(const ServerOptions& options);
  void CountInto(Metrics& m);  // what the metrics read and hear of
};

namespace {

// Threads of WatchSearch's completion queue: each runs a stream's next step (a write's start,
// a completion) and never blocks; two as gRPC's own callback threads were.
constexpr int kWatchThreads = 2;

Result<std::string> ReadPem(const std::filesystem::path& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return Status::InvalidArgument(std::string(what) + " '" + path.string() + "' cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find("-----BEGIN ") == std::string::npos)
    return Status::InvalidArgument(std::string(what) + " '" + path.string() + "' is not PEM");
  return text.str();
}

Result<std::shared_ptr<grpc::ServerCredentials>> TlsCredentials(const ServerOptions& options) {
  if (options.tls_cert.empty() != options.tls_key.empty())
    return Status::InvalidArgument("give both --tls-cert and --tls-key, or neither");
  SEEKD_ASSIGN_OR_RETURN(auto cert, ReadPem(options.tls_cert, "the TLS certificate"));
  SEEKD_ASSIGN_OR_RETURN(auto key, ReadPem(options.tls_key, "the TLS key"));
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({key, cert});
  if (!options.tls_client_ca.empty()) {
    SEEKD_ASSIGN_OR_RETURN(auto ca, ReadPem(options.tls_client_ca, "the client CA"));
    ssl.pem_root_certs = ca;
    ssl.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(ssl);
}

// Secure by default: a non-loopback address needs TLS and tokens unless the operator says
// otherwise; the token check runs in every case where gRPC allows it (TLS, or local
// credentials on loopback).
Result<std::shared_ptr<grpc::ServerCredentials>> Credentials(const ServerOptions& options,
                                                             TokenRegistry& tokens,
                                                             std::shared_ptr<AuthProcessor>& auth) {
  const bool loopback = IsLoopbackAddress(options.listen);
  const bool tls = !options.tls_cert.empty() || !options.tls_key.empty();
  if (!loopback && options.anonymous && !options.insecure_allow_anonymous) {
    return Status::FailedPrecondition(
        "anonymous access is allowed on a loopback address only; seekd listens on " +
        Quoted(options.listen) + " (drop 'anonymous', or add --insecure-allow-anonymous)");
  }
  if (!loopback && !tls) {
    if (!options.insecure_allow_anonymous) {
      return Status::FailedPrecondition(
          "seekd listens on " + Quoted(options.listen) +
          ", which is not a loopback address, without TLS: give --tls-cert and --tls-key (and "
          "create tokens: docs/security.md), or --insecure-allow-anonymous to serve it in plain "
          "text with no access control");
    }
    SPDLOG_WARN(
        "seekd serves {} in plain text with no access control "
        "(--insecure-allow-anonymous): anyone who reaches the port is admin",
        options.listen);
    return grpc::InsecureServerCredentials();
  }
  std::shared_ptr<grpc::ServerCredentials> credentials;
  if (tls) {
    SEEKD_ASSIGN_OR_RETURN(auto made, TlsCredentials(options));
    credentials = made;
  } else {
    credentials = grpc::experimental::LocalServerCredentials(
        options.listen.rfind("unix:", 0) == 0 ? UDS : LOCAL_TCP);
  }
  if (options.anonymous) {
    SPDLOG_WARN("seekd lets callers without a token act as {} ({})", ToString(*options.anonymous),
                options.insecure_allow_anonymous ? "--insecure-allow-anonymous" : "loopback only");
  }
  auth = std::make_shared<AuthProcessor>(tokens, options.anonymous,
                                         options.auth_failures_per_minute, options.photo_role);
  credentials->SetAuthMetadataProcessor(auth);
  return credentials;
}

// The HTTP port follows the gRPC port's rules: off a loopback address it needs TLS, unless
// the operator said --insecure-allow-anonymous; it then has the same (lack of) checks.
Result<std::unique_ptr<HttpGateway>> StartHttp(const ServerOptions& options,
                                               grpc::Server& grpc_server,
                                               std::shared_ptr<AuthProcessor> auth) {
  const bool tls = !options.tls_cert.empty();
  if (!IsLoopbackAddress(options.http_listen) && !tls && !options.insecure_allow_anonymous) {
    return Status::FailedPrecondition(
        "seekd would serve HTTP on " + Quoted(options.http_listen) +
        ", which is not a loopback address, without TLS: give --tls-cert and --tls-key, or "
        "--insecure-allow-anonymous to serve it in plain text with no access control");
  }
  HttpOptions http{options.http_listen, options.tls_cert, options.tls_key, options.tls_client_ca,
                   std::move(auth)};
  http.heartbeat = options.http_heartbeat;
  return HttpGateway::Start(http, grpc_server);
}

}  // namespace

Server::Server(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Server::~Server() { Shutdown(std::chrono::milliseconds(0)); }

Result<std::unique_ptr<Server>> Server::Start(const ServerOptions& options) {
  auto impl = std::make_unique<Impl>();
  SEEKD_RETURN_IF_ERROR(impl->OpenStorage(options));
  SEEKD_RETURN_IF_ERROR(impl->MakeServices(options));
  ApplyProcessSettings();
  SEEKD_RETURN_IF_ERROR(impl->Listen(options));
  SPDLOG_INFO("seekd listening on {} (port {}), database {}", options.listen, impl->port,
              impl->db->path().string());
  SPDLOG_INFO("access: {}; {}", options.tls_cert.empty() ? "no TLS" : "TLS",
              options.anonymous
                  ? "callers without a token are " + std::string(ToString(*options.anonymous))
                  : std::string("every call but health needs a token"));
  return std::unique_ptr<Server>(new Server(std::move(impl)));
}

Status Server::Impl::OpenStorage(const ServerOptions& options) {
  SEEKD_ASSIGN_OR_RETURN(lock, InstanceLock::Acquire(options.db_path));
  SEEKD_ASSIGN_OR_RETURN(db, storage::Database::Open(options.db_path, storage::SeekdMigrations(),
                                                     options.db_max_bytes));
  calendar = options.calendar ? options.calendar : std::make_shared<SystemClock>();
  retention = std::make_unique<PhotoRetention>(*db, calendar, options.photo_retention_days);
  // Searches that were running when the server last stopped cannot resume.
  SEEKD_ASSIGN_OR_RETURN(auto interrupted, storage::SearchRepository(*db).InterruptUnfinished());
  for (const auto& id : interrupted)
    SPDLOG_WARN("search {}: INTERRUPTED (the server had stopped)", id);
  return Status::Ok();
}

Status Server::Impl::MakeServices(const ServerOptions& options) {
  maps = std::make_unique<MapServiceImpl>(*db, options.import_limits);
  locations = std::make_unique<LocationServiceImpl>(*db);
  metrics = std::make_unique<Metrics>();
  models = std::make_unique<ObjectModels>(*db);
  objects = std::make_unique<ObjectServiceImpl>(*db, *models, *calendar);
  costmaps = std::make_unique<CostmapCache>();
  robots = std::make_unique<RobotRegistry>(*db, *models, options.models_dir);
  for (const auto& robot : options.robots) {
    if (Status s = robots->AddConfigured(robot); !s.ok()) return s;
    SPDLOG_INFO("robot {}: {} adapter configured", robot.id, robot.adapter);
  }
  if (options.add_robots) {
    if (Status s = options.add_robots(*robots); !s.ok()) return s;
  }
  events = std::make_unique<EventLog>(*db);
  executor = std::make_unique<SearchExecutor>(*db, *costmaps, *robots, *events, calendar);
  tokens = std::make_unique<TokenRegistry>(*db, options.anonymous);
  if (Status s = tokens->Load(); !s.ok()) return s;
  tokens->SetOnRevoke([log = events.get()] { log->WakeAll(); });
  token_service = std::make_unique<TokenServiceImpl>(*tokens);
  searches = std::make_unique<SearchServiceImpl>(*db, *costmaps, *executor, *events, *tokens);
  robot_service = std::make_unique<RobotServiceImpl>(*robots);
  operations = std::make_unique<OperationsServiceImpl>(*metrics);
  CountInto(*metrics);
  return Status::Ok();
}

void Server::Impl::CountInto(Metrics& m) {
  executor->SetStartObserver([&m](const storage::SearchRecord& search) {
    m.SearchStarted(search.id, search.robot_id, search.cost_function);
  });
  events->SetStoredObserver(
      [&m](const std::string& id, const v1::SearchEvent& e) { m.EventStored(id, e); });
  robots->SetDetectorObserver(
      [&m](const std::string& robot_id, double seconds) { m.DetectorAnswered(robot_id, seconds); });
  m.Read("seekd_watchers", [log = events.get()] {
    return Metrics::Samples{{{}, static_cast<double>(log->Watchers())}};
  });
  m.Read("seekd_robot_busy", [registry = robots.get()] {
    Metrics::Samples out;
    for (const auto& [id, search] : registry->Assignments()) {
      out.push_back({{{"robot", id}}, search.empty() ? 0.0 : 1.0});
    }
    return out;
  });
  m.Read("seekd_database_bytes", [path = db->path()] {
    Metrics::Samples out;
    for (const auto& [file, suffix] : {std::pair{"database", ""}, {"wal", "-wal"}}) {
      std::error_code error;
      const auto size = std::filesystem::file_size(path.string() + suffix, error);
      out.push_back({{{"file", file}}, error ? 0.0 : static_cast<double>(size)});
    }
    return out;
  });
}

Status Server::Impl::Listen(const ServerOptions& options) {
  SEEKD_ASSIGN_OR_RETURN(const auto credentials, Credentials(options, *tokens, auth));
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen, credentials, &port);
  ApplyBuilderSettings(builder, options.max_message_bytes);
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> guards;
  guards.push_back(MakeStatusGuardFactory());
  guards.push_back(MakeAuditFactory(*tokens));
  guards.push_back(MakeRpcMetricsFactory(*metrics));
  builder.experimental().SetInterceptorCreators(std::move(guards));
  builder.RegisterService(maps.get());
  builder.RegisterService(locations.get());
  builder.RegisterService(objects.get());
  builder.RegisterService(searches.get());
  auto watch_queue = builder.AddCompletionQueue();
  builder.RegisterService(robot_service.get());
  builder.RegisterService(token_service.get());
  builder.RegisterService(operations.get());
  grpc_server = builder.BuildAndStart();
  if (!grpc_server || port == 0) {
    return Status::Unavailable("cannot listen on '" + options.listen +
                               "' (address in use or not valid?)");
  }
  watch_streams =
      std::make_unique<WatchStreams>(*searches, std::move(watch_queue), *db, *events, *tokens);
  watch_streams->Start(kWatchThreads);
  if (!options.http_listen.empty()) {
    auto started = StartHttp(options, *grpc_server, auth);
    if (!started.ok()) {
      grpc_server->Shutdown();
      return started.status();
    }
    http = std::move(started).value();
  }
  return Status::Ok();
}

int Server::port() const { return impl_->port; }

int Server::http_port() const { return impl_->http ? impl_->http->port() : 0; }

void Server::Shutdown(std::chrono::milliseconds grace) {
  std::call_once(impl_->shutdown_once, [&] {
    // Health checks see NOT_SERVING from the first moment of the shutdown.
    if (impl_->grpc_server && impl_->grpc_server->GetHealthCheckService())
      impl_->grpc_server->GetHealthCheckService()->Shutdown();
    // Running searches end INTERRUPTED first, so that their watchers get a FINISHED event.
    if (impl_->executor) impl_->executor->Shutdown();
    if (impl_->http) impl_->http->Stop();
    if (impl_->grpc_server) {
      impl_->grpc_server->Shutdown(std::chrono::system_clock::now() + grace);
      impl_->grpc_server->Wait();
    }
    if (impl_->watch_streams) impl_->watch_streams->Stop();
    impl_->db.reset();
    SPDLOG_INFO("seekd stopped; database closed");
  });
}

void Server::Wait() {
  if (impl_->grpc_server) impl_->grpc_server->Wait();
}

}  // namespace seekd::server
