// What a robot behind a driver costs: one driver call over loopback (GetPose needs
// no session; Rotate is a motion under the session rule), with p50/p99 as counters; and a full
// arena search through a real seekd, on the in-process simulator and on the same simulator
// behind the driver protocol.
#include <benchmark/benchmark.h>
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "seekd/driver/service.hpp"
#include "seekd/driver/sim_world.hpp"
#include "mock_robot.hpp"
#include "seekd/hw/remote.hpp"
#include "seekd/server/server.hpp"
#include "seekd/v1/locations.grpc.pb.h"
#include "seekd/v1/maps.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"

namespace seekd {
namespace {

using namespace std::chrono_literals;

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path Data(const std::string& file) {
  return std::filesystem::path(SEEKD_DATA_DIR) / file;
}

// A driver for `robot` on a free loopback port.
struct Driver {
  Driver(const std::string& id, hw::RobotAdapter::Ptr robot, hw::Detector::Ptr detector,
         Clock::Ptr clock, double time_scale) {
    driver::DriverIdentity identity;
    identity.robot_id = id;
    identity.driver = "bench";
    identity.capabilities = {driver::pb::PLACE_AT, driver::pb::DETECT};
    identity.time_scale = time_scale;
    service = std::make_unique<driver::DriverService>(identity, robot, detector, clock);
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    builder.RegisterService(service.get());
    server = builder.BuildAndStart();
  }
  ~Driver() { server->Shutdown(std::chrono::system_clock::now()); }
  std::string address() const { return "127.0.0.1:" + std::to_string(port); }

  int port = 0;
  std::unique_ptr<driver::DriverService> service;
  std::unique_ptr<grpc::Server> server;
};

void Percentiles(benchmark::State& state, std::vector<double>& us) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
}

// 0: GetPose, 1: Rotate.
void BM_DriverCall(benchmark::State& state) {
  auto robot = std::make_shared<hw::MockRobot>();
  Driver driver("bench-1", robot, nullptr, std::make_shared<VirtualClock>(), 0);
  hw::RemoteOptions options;
  options.robot_id = "bench-1";
  options.address = driver.address();
  hw::RemoteRobot remote(options);
  if (!remote.WaitReady(5s).ok()) {
    state.SkipWithError("the driver did not connect");
    return;
  }
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto deadline = t0 + 2s;
    const bool ok =
        state.range(0) == 0 ? remote.GetPose(deadline).ok() : remote.Rotate(0.1, deadline).ok();
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    if (!ok) state.SkipWithError("the call failed");
  }
  Percentiles(state, us);
}
BENCHMARK(BM_DriverCall)->ArgName("rotate")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The arena search of the service tests (glasses and keys from the scenarios' start), run to
// its end through a real seekd. remote 0: in-process simulator, 1: the simulator behind a
// driver; scale: the simulator's time_scale (0: robot time costs no wall time, so only seekd's
// own work and the calls are measured; 100: paced, 100 times faster than real time).
// The arena's map and furniture, imported as a client would.
void ImportArena(const std::shared_ptr<grpc::Channel>& channel) {
  grpc::ClientContext c1, c2;
  v1::ImportMapRequest map;
  map.set_name("arena");
  map.set_yaml(Read(Data("arena.yaml")));
  map.set_image_data(Read(Data("arena.pgm")));
  v1::Map m;
  (void)v1::MapService::NewStub(channel)->ImportMap(&c1, map, &m);
  v1::ImportLocationsRequest locations;
  locations.set_map("arena");
  locations.set_geojson(Read(Data("arena.geojson")));
  v1::ImportLocationsResponse r;
  (void)v1::LocationService::NewStub(channel)->ImportLocations(&c2, locations, &r);
}

// One search for the glasses and keys, watched to its end: its events; -1 when it could not
// start, 0 when it did not succeed.
int SearchOnce(v1::SearchService::Stub& search) {
  v1::StartSearchRequest request;
  request.set_map("arena");
  request.add_targets("glasses");
  request.add_targets("keys");
  request.set_robot("sim-1");
  request.mutable_start()->set_x(8.5);
  request.mutable_start()->set_y(6.5);
  v1::Search started;
  grpc::ClientContext ctx;
  if (!search.StartSearch(&ctx, request, &started).ok()) return -1;
  grpc::ClientContext watch;
  v1::WatchSearchRequest w;
  w.set_id(started.id());
  auto reader = search.WatchSearch(&watch, w);
  v1::SearchEvent e;
  int events = 0;
  while (reader->Read(&e)) ++events;
  (void)reader->Finish();
  return e.state() == v1::SUCCEEDED ? events : 0;
}

void BM_ArenaSearch(benchmark::State& state) {
  const bool remote = state.range(0) == 1;
  const double scale = static_cast<double>(state.range(1));
  server::RobotConfig sim;
  sim.sim.time_scale = scale;
  sim.id = "sim-1";
  sim.adapter = "sim";
  sim.start = Pose2D{8.5, 6.5, 3.14159};
  sim.objects = {{"glasses", {0.55, 3.65}}, {"keys", {7.2, 3.3}}};
  auto world = driver::LoadSimWorld(Data("arena.yaml"), Data("arena.geojson"), sim.objects);
  auto clock = std::make_shared<VirtualClock>();
  auto robot = std::make_shared<hw::SimRobot>(std::move(world).value(), sim.sim, *sim.start, clock);
  Driver driver("sim-1", robot, std::make_shared<hw::SimDetector>(robot), clock, scale);
  if (remote) {
    sim.adapter = "remote";
    sim.remote.robot_id = "sim-1";
    sim.remote.address = driver.address();
  }
  std::random_device rd;
  const auto dir = std::filesystem::temp_directory_path() / ("seekd-bench-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.db_path = dir / "seekd.db";
  options.anonymous = server::Role::kAdmin;
  options.robots = {sim};
  auto srv = server::Server::Start(options).value();
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(srv->port()),
                                     grpc::InsecureChannelCredentials());
  ImportArena(channel);
  auto search = v1::SearchService::NewStub(channel);
  std::this_thread::sleep_for(300ms);  // the remote robot's first session
  int events = 0;
  for (auto _ : state) {
    events = SearchOnce(*search);
    if (events < 0) {
      state.SkipWithError("StartSearch failed");
      break;
    }
    if (events == 0) state.SkipWithError("the search did not succeed");
  }
  state.counters["events"] = events;
  state.counters["rpcs"] = static_cast<double>(driver.service->calls()) / state.iterations();
  srv->Shutdown();
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ArenaSearch)
    ->ArgNames({"remote", "scale"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArenaSearch)
    ->ArgNames({"remote", "scale"})
    ->Args({0, 100})
    ->Args({1, 100})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace seekd

BENCHMARK_MAIN();
