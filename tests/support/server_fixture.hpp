#pragma once
// A real seekd server on an ephemeral loopback port with a temporary SQLite file.

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>

#include "arena_robot.hpp"
#include "seekd/server/auth.hpp"
#include "seekd/server/server.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/v1/locations.grpc.pb.h"
#include "seekd/v1/maps.grpc.pb.h"
#include "seekd/v1/objects.grpc.pb.h"
#include "test_support.hpp"

namespace seekd::testing {

struct ServerTest : ::testing::Test {
  void SetUp() override { StartServer(); }
  void TearDown() override { StopServer(); }

  void StartServer() {
    server::ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.db_path = dir.path() / "seekd.db";
    options.import_limits.max_width = 4000;
    options.import_limits.max_height = 4000;
    options.anonymous = server::Role::kAdmin;  // the access tests (auth_test) set their own
    ConfigureOptions(options);
    auto started = server::Server::Start(options);
    ASSERT_TRUE(started.ok()) << started.status().ToString();
    server = std::move(started).value();
    channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()),
                                  grpc::InsecureChannelCredentials());
    maps = v1::MapService::NewStub(channel);
    locations = v1::LocationService::NewStub(channel);
    objects = v1::ObjectService::NewStub(channel);
  }

  // Tests adjust the server's options here (robots, limits).
  virtual void ConfigureOptions(server::ServerOptions&) {}

  // Stores a token "<role>-1" for each role in the server's database (before it starts) and
  // returns their bearer strings by role.
  static std::map<server::Role, std::string> CreateRoleTokens(
      const server::ServerOptions& options) {
    std::map<server::Role, std::string> out;
    auto db = storage::Database::Open(options.db_path, storage::SeekdMigrations());
    EXPECT_TRUE(db.ok()) << db.status().ToString();
    if (!db.ok()) return out;
    for (server::Role r : {server::Role::kViewer, server::Role::kOperator, server::Role::kAdmin}) {
      auto made = server::CreateToken(**db, std::string(server::ToString(r)) + "-1", r);
      EXPECT_TRUE(made.ok()) << made.status().ToString();
      if (made.ok()) out[r] = made->bearer;
    }
    return out;
  }

  // The HTTP port on a free loopback port, no anonymous callers, the arena's simulated robot,
  // and a token per role (returned by role).
  static std::map<server::Role, std::string> ServeHttpWithTokens(server::ServerOptions& options) {
    options.http_listen = "127.0.0.1:0";
    options.anonymous = std::nullopt;
    options.robots = {ArenaSimRobot()};
    return CreateRoleTokens(options);
  }

  void StopServer() {
    maps.reset();
    locations.reset();
    objects.reset();
    channel.reset();
    if (server) server->Shutdown();
    server.reset();
  }

  // A context with a 10 s deadline.
  static std::unique_ptr<grpc::ClientContext> Ctx() {
    auto ctx = std::make_unique<grpc::ClientContext>();
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    return ctx;
  }

  v1::ImportMapRequest ArenaImport(const std::string& name = "arena") {
    v1::ImportMapRequest request;
    request.set_name(name);
    request.set_yaml(ReadFile(ReferenceData("arena.yaml")));
    request.set_image_data(ReadFile(ReferenceData("arena.pgm")));
    return request;
  }

  // Imports the reference arena and its five locations.
  void ImportArena() {
    v1::Map map;
    auto status = maps->ImportMap(Ctx().get(), ArenaImport(), &map);
    ASSERT_TRUE(status.ok()) << status.error_message();
    v1::ImportLocationsRequest request;
    request.set_map("arena");
    request.set_geojson(ReadFile(ReferenceData("arena.geojson")));
    v1::ImportLocationsResponse response;
    status = locations->ImportLocations(Ctx().get(), request, &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }

  TempDir dir;
  std::unique_ptr<server::Server> server;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::MapService::Stub> maps;
  std::unique_ptr<v1::LocationService::Stub> locations;
  std::unique_ptr<v1::ObjectService::Stub> objects;
};

}  // namespace seekd::testing
