#include "seekd/server/server.hpp"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <mutex>

#include "grpc/health/v1/health.pb.h"
#include "seekd/server/instance_lock.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/storage/search_repository.hpp"
#include "services.hpp"
#include "status_guard.hpp"

namespace seekd::server {

struct Server::Impl {
  std::unique_ptr<InstanceLock> lock;  // released last, after the database is closed
  std::unique_ptr<storage::Database> db;
  std::unique_ptr<MapServiceImpl> maps;
  std::unique_ptr<LocationServiceImpl> locations;
  std::unique_ptr<ObjectServiceImpl> objects;
  std::unique_ptr<CostmapCache> costmaps;
  std::unique_ptr<RobotRegistry> robots;
  std::unique_ptr<EventLog> events;
  std::unique_ptr<SearchExecutor> executor;
  std::unique_ptr<SearchServiceImpl> searches;
  std::unique_ptr<RobotServiceImpl> robot_service;
  std::unique_ptr<grpc::Server> grpc_server;
  int port = 0;
  std::once_flag shutdown_once;
};

Server::Server(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Server::~Server() { Shutdown(std::chrono::milliseconds(0)); }

Result<std::unique_ptr<Server>> Server::Start(const ServerOptions& options) {
  auto impl = std::make_unique<Impl>();
  auto lock = InstanceLock::Acquire(options.db_path);
  if (!lock.ok()) return lock.status();
  impl->lock = std::move(lock).value();
  auto db =
      storage::Database::Open(options.db_path, storage::SeekdMigrations(), options.db_max_bytes);
  if (!db.ok()) return db.status();
  impl->db = std::move(db).value();
  impl->maps = std::make_unique<MapServiceImpl>(*impl->db, options.import_limits);
  impl->locations = std::make_unique<LocationServiceImpl>(*impl->db);
  impl->objects = std::make_unique<ObjectServiceImpl>(*impl->db);
  // Searches that were running when the server last stopped cannot resume.
  auto interrupted = storage::SearchRepository(*impl->db).InterruptUnfinished();
  if (!interrupted.ok()) return interrupted.status();
  for (const auto& id : *interrupted)
    spdlog::warn("search {}: INTERRUPTED (the server had stopped)", id);
  impl->costmaps = std::make_unique<CostmapCache>();
  impl->robots = std::make_unique<RobotRegistry>(*impl->db);
  for (const auto& robot : options.robots) {
    if (Status s = impl->robots->AddConfigured(robot); !s.ok()) return s;
    spdlog::info("robot {}: {} adapter configured", robot.id, robot.adapter);
  }
  if (options.add_robots) {
    if (Status s = options.add_robots(*impl->robots); !s.ok()) return s;
  }
  impl->events = std::make_unique<EventLog>(*impl->db);
  impl->executor =
      std::make_unique<SearchExecutor>(*impl->db, *impl->costmaps, *impl->robots, *impl->events);
  impl->searches = std::make_unique<SearchServiceImpl>(*impl->db, *impl->costmaps, *impl->executor,
                                                       *impl->events);
  impl->robot_service = std::make_unique<RobotServiceImpl>(*impl->robots);

  // Keep the health proto's descriptor linked in, so reflection can describe the service.
  (void)grpc::health::v1::HealthCheckRequest::descriptor();
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen, grpc::InsecureServerCredentials(), &impl->port);
  // gRPC sets SO_REUSEPORT by default, which would let a second seekd share the port
  // silently; a taken port must be an error at start-up instead.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.SetMaxReceiveMessageSize(options.max_message_bytes);
  builder.SetMaxSendMessageSize(options.max_message_bytes);
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> guards;
  guards.push_back(MakeStatusGuardFactory());
  builder.experimental().SetInterceptorCreators(std::move(guards));
  builder.RegisterService(impl->maps.get());
  builder.RegisterService(impl->locations.get());
  builder.RegisterService(impl->objects.get());
  builder.RegisterService(impl->searches.get());
  builder.RegisterService(impl->robot_service.get());
  impl->grpc_server = builder.BuildAndStart();
  if (!impl->grpc_server || impl->port == 0) {
    return Status::Unavailable("cannot listen on '" + options.listen +
                               "' (address in use or not valid?)");
  }
  spdlog::info("seekd listening on {} (port {}), database {}", options.listen, impl->port,
               impl->db->path().string());
  return std::unique_ptr<Server>(new Server(std::move(impl)));
}

int Server::port() const { return impl_->port; }

void Server::Shutdown(std::chrono::milliseconds grace) {
  std::call_once(impl_->shutdown_once, [&] {
    // Health checks see NOT_SERVING from the first moment of the shutdown.
    if (impl_->grpc_server && impl_->grpc_server->GetHealthCheckService())
      impl_->grpc_server->GetHealthCheckService()->Shutdown();
    // Running searches end INTERRUPTED first, so that their watchers get a FINISHED event.
    if (impl_->executor) impl_->executor->Shutdown();
    if (impl_->grpc_server) {
      impl_->grpc_server->Shutdown(std::chrono::system_clock::now() + grace);
      impl_->grpc_server->Wait();
    }
    impl_->db.reset();
    spdlog::info("seekd stopped; database closed");
  });
}

void Server::Wait() {
  if (impl_->grpc_server) impl_->grpc_server->Wait();
}

}  // namespace seekd::server
