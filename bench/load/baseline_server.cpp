// The baseline for seekd's unary figures: a minimal gRPC C++ server (the same synchronous
// service API and defaults as seekd) whose MapService returns one constant reply, the reference
// home as seekd lists it. seekd's ListMaps/GetMap throughput is reported as a share of this
// server's, measured by the same load generator in the same run.
//
//   seekd-baseline-server --listen 127.0.0.1:50061

#include <grpcpp/grpcpp.h>
#include <pthread.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "seekd/v1/maps.grpc.pb.h"

namespace {

class ConstantMaps final : public seekd::v1::MapService::Service {
 public:
  ConstantMaps() {
    seekd::v1::Map& m = *list_.add_maps();
    m.set_id("map-1");
    m.set_name("arena");
    m.set_resolution(0.05);
    m.set_width(200);
    m.set_height(160);
    m.mutable_origin()->set_x(-0.5);
    m.mutable_origin()->set_y(-0.5);
    m.set_free_cells(21000);
    m.set_occupied_cells(4000);
    m.set_unknown_cells(7000);
    m.set_occupied_thresh(0.65);
    m.set_free_thresh(0.196);
    m.set_mode("trinary");
    m.mutable_create_time()->set_seconds(1765000000);
    m.set_location_count(14);
    map_ = m;
  }
  grpc::Status ListMaps(grpc::ServerContext*, const seekd::v1::ListMapsRequest*,
                        seekd::v1::ListMapsResponse* response) override {
    *response = list_;
    return grpc::Status::OK;
  }
  grpc::Status GetMap(grpc::ServerContext*, const seekd::v1::GetMapRequest*,
                      seekd::v1::Map* response) override {
    *response = map_;
    return grpc::Status::OK;
  }

 private:
  seekd::v1::ListMapsResponse list_;
  seekd::v1::Map map_;
};

}  // namespace

int main(int argc, char** argv) {
  std::string listen = "127.0.0.1:50061";
  CLI::App app{"seekd-baseline-server: a constant-reply MapService, the load figures' baseline"};
  app.add_option("--listen", listen, "address to listen on");
  CLI11_PARSE(app, argc, argv);
  // SIGINT and SIGTERM are waited for below, not handled: blocked before gRPC starts threads.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  ConstantMaps maps;
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(listen, grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&maps);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    std::cerr << "seekd-baseline-server: cannot listen on " << listen << "\n";
    return 1;
  }
  std::cout << "listening on " << listen << std::endl;
  int signal = 0;
  sigwait(&stop_signals, &signal);
  server->Shutdown();
  return 0;
}
