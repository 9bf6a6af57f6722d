// Benchmarks for the planner's pieces and for PlanSearch, on the reference arena and on a
// synthetic 2000 x 2000-cell home with 100 locations. Run: build/bench/planner_bench
#include <benchmark/benchmark.h>
#include <grpcpp/grpcpp.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "seekd/maps/costmap.hpp"
#include "seekd/maps/geojson.hpp"
#include "seekd/maps/path_distance.hpp"
#include "seekd/maps/viewpoints.hpp"
#include "seekd/server/planning.hpp"
#include "seekd/server/server.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/v1/search.grpc.pb.h"

namespace {

using namespace seekd;

std::string ReadFile(const std::string& name) {
  std::ifstream in(std::filesystem::path(SEEKD_DATA_DIR) / name, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

maps::OccupancyGrid ArenaGrid() {
  auto yaml = maps::ParseMapYaml(ReadFile("arena.yaml"));
  return maps::DecodeMapImage(*yaml, ReadFile("arena.pgm")).value();
}

std::vector<maps::LocationSpec> ArenaLocations() {
  maps::GridInfo g;
  g.width = 200;
  g.height = 160;
  return maps::ParseLocationsGeoJson(ReadFile("arena.geojson"), &g).value();
}

// A 100 x 100 m home at 0.05 m: walls round it and a 10 x 10 lattice of 1.2 x 0.8 m tables.
struct LargeHome {
  std::string pgm;
  std::vector<maps::LocationSpec> locations;
};

LargeHome MakeLargeHome() {
  const int n = 2000;
  std::vector<std::uint8_t> px(static_cast<size_t>(n) * n, 254);
  LargeHome home;
  auto block = [&](double x0, double y0, double x1, double y1) {
    for (int row = static_cast<int>(y0 / 0.05); row < static_cast<int>(y1 / 0.05); ++row) {
      for (int col = static_cast<int>(x0 / 0.05); col < static_cast<int>(x1 / 0.05); ++col) {
        px[static_cast<size_t>(n - 1 - row) * n + col] = 0;  // image rows run top-down
      }
    }
  };
  block(0, 0, 100, 0.1);
  block(0, 99.9, 100, 100);
  block(0, 0, 0.1, 100);
  block(99.9, 0, 100, 100);
  const char* objects[] = {"glasses", "keys", "phone"};
  const char* cats[] = {"impossible", "unlikely", "likely", "guaranteed"};
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      const double x = 5 + i * 10, y = 5 + j * 10;
      block(x, y, x + 1.2, y + 0.8);
      maps::LocationSpec spec;
      spec.name = "table " + std::to_string(i * 10 + j);
      spec.polygon = {{x, y}, {x + 1.2, y}, {x + 1.2, y + 0.8}, {x, y + 0.8}};
      for (int k = 0; k < 3; ++k) {
        spec.priors[objects[k]] = *ParsePriorCategory(cats[(i * 7 + j * 3 + k) % 4]);
      }
      home.locations.push_back(std::move(spec));
    }
  }
  home.pgm = "P5\n2000 2000\n255\n" + std::string(px.begin(), px.end());
  return home;
}

void BM_PointPolygonDistance(benchmark::State& state) {
  // A regular polygon with range(0) vertices.
  maps::Polygon polygon;
  for (int i = 0; i < state.range(0); ++i) {
    const double a = 2 * M_PI * i / state.range(0);
    polygon.emplace_back(std::cos(a), std::sin(a));
  }
  Eigen::Vector2d p(1.7, 0.3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(maps::PointPolygonDistance(polygon, p));
    p.x() += 1e-9;
  }
}
BENCHMARK(BM_PointPolygonDistance)->Arg(4)->Arg(32);

// Self-intersection check of a dense circle (1 m radius) with range(0) vertices: the sweep is
// O(n log n). 10,000 is the accepted maximum; 100,000 is the size that took 88 s before.
void BM_FindSelfContactCircle(benchmark::State& state) {
  maps::Polygon polygon;
  for (int i = 0; i < state.range(0); ++i) {
    const double a = 2 * M_PI * i / state.range(0);
    polygon.emplace_back(std::cos(a), std::sin(a));
  }
  for (auto _ : state) benchmark::DoNotOptimize(maps::FindSelfContact(polygon));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_FindSelfContactCircle)
    ->RangeMultiplier(10)
    ->Range(100, 100'000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNLogN);

void BM_ViewpointsArenaLocation(benchmark::State& state) {
  const maps::Costmap costmap(ArenaGrid());
  const auto locations = ArenaLocations();
  const auto component = costmap.Components()[costmap.Index(*costmap.CellAt({8.5, 6.5}))];
  std::mt19937_64 rng(1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        maps::GenerateViewpoints(locations[1].polygon, costmap, component, {}, rng));
  }
}
BENCHMARK(BM_ViewpointsArenaLocation)->Unit(benchmark::kMicrosecond);

void BM_CostmapArena(benchmark::State& state) {
  const auto grid = ArenaGrid();
  for (auto _ : state) {
    maps::Costmap costmap(grid);
    benchmark::DoNotOptimize(costmap.Components().data());
  }
}
BENCHMARK(BM_CostmapArena)->Unit(benchmark::kMicrosecond);

void BM_DistanceMatrixArena(benchmark::State& state) {
  const maps::Costmap costmap(ArenaGrid());
  // The start and one point beside each of the five locations.
  const std::vector<Eigen::Vector2d> points = {{8.5, 6.5}, {7.6, 4.2}, {8.2, 2.4},
                                               {3.8, 1.4}, {1.5, 3.0}, {1.4, 5.1}};
  for (auto _ : state) benchmark::DoNotOptimize(maps::DistanceMatrix(costmap, points));
}
BENCHMARK(BM_DistanceMatrixArena)->Unit(benchmark::kMicrosecond);

void BM_DistanceMatrixLarge(benchmark::State& state) {
  const LargeHome home = MakeLargeHome();
  auto yaml = maps::ParseMapYaml(
      "resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  maps::ImportLimits limits;
  const maps::Costmap costmap(*maps::DecodeMapImage(*yaml, home.pgm, limits));
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < state.range(0); ++i)
    points.emplace_back(4 + (i % 10) * 10, 4 + (i / 10) * 10);
  for (auto _ : state) benchmark::DoNotOptimize(maps::DistanceMatrix(costmap, points));
}
BENCHMARK(BM_DistanceMatrixLarge)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(3);

// PlanSearch's work behind the gRPC layer: SQLite reads, the (cached) costmap, viewpoints and
// the greedy order.
struct PlanFixture {
  explicit PlanFixture(bool large) {
    path = std::filesystem::temp_directory_path() /
           ("seekd-bench-" + std::to_string(::getpid()) + (large ? "-large.db" : ".db"));
    std::filesystem::remove(path);
    db = storage::Database::Open(path, storage::SeekdMigrations()).value();
    storage::NewMap map;
    map.name = "home";
    std::vector<maps::LocationSpec> specs;
    if (large) {
      LargeHome home = MakeLargeHome();
      map.yaml_text =
          "resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
      map.image = std::move(home.pgm);
      specs = std::move(home.locations);
      request.start = {2.0, 2.0};
    } else {
      map.yaml_text = ReadFile("arena.yaml");
      map.image = ReadFile("arena.pgm");
      specs = ArenaLocations();
      request.start = {8.5, 6.5};
    }
    map.yaml = maps::ParseMapYaml(map.yaml_text).value();
    map.grid = maps::DecodeMapImage(map.yaml, map.image).value();
    (void)storage::MapRepository(*db).Create(map).value();
    (void)storage::LocationRepository(*db).Import("home", specs, false).value();
    request.map = "home";
    request.targets = {"glasses", "keys"};
  }
  ~PlanFixture() {
    db.reset();
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  }
  std::filesystem::path path;
  std::unique_ptr<storage::Database> db;
  server::PlanRequest request;
};

void BM_PlanSearchArena(benchmark::State& state) {
  PlanFixture f(false);
  f.request.distance =
      state.range(0) ? server::DistanceKind::kPath : server::DistanceKind::kEuclidean;
  server::CostmapCache cache;
  for (auto _ : state) benchmark::DoNotOptimize(server::MakePlan(*f.db, cache, f.request).value());
}
BENCHMARK(BM_PlanSearchArena)->ArgName("path")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The expected-time planner through MakePlan: viewpoints, the path matrix, the exact programme
// (arena) or the heuristic (100 locations on 2000 x 2000 cells).
void BM_PlanSearchExpectedTime(benchmark::State& state) {
  PlanFixture f(state.range(0) != 0);
  f.request.cost = planner::CostFunction::kExpectedTime;
  server::CostmapCache cache;
  (void)server::MakePlan(*f.db, cache, f.request).value();  // warm the cache
  for (auto _ : state) benchmark::DoNotOptimize(server::MakePlan(*f.db, cache, f.request).value());
}
BENCHMARK(BM_PlanSearchExpectedTime)
    ->ArgName("large")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

void BM_PlanSearch100Locations2000Cells(benchmark::State& state) {
  PlanFixture f(true);
  f.request.distance =
      state.range(0) ? server::DistanceKind::kPath : server::DistanceKind::kEuclidean;
  auto cache = std::make_unique<server::CostmapCache>();
  const bool cold = state.range(1) != 0;
  if (!cold) (void)server::MakePlan(*f.db, *cache, f.request).value();  // warm the cache
  for (auto _ : state) {
    if (cold) {
      state.PauseTiming();
      cache = std::make_unique<server::CostmapCache>();
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(server::MakePlan(*f.db, *cache, f.request).value());
  }
}
BENCHMARK(BM_PlanSearch100Locations2000Cells)
    ->ArgNames({"path", "cold"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// The whole call: a real server on loopback, a client stub, protobuf both ways.
void BM_PlanSearchArenaGrpc(benchmark::State& state) {
  PlanFixture f(false);
  const auto db_path = f.path;
  f.db.reset();  // the server opens the file itself
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.db_path = db_path;
  options.anonymous = server::Role::kOperator;
  auto srv = server::Server::Start(options).value();
  auto stub = v1::SearchService::NewStub(grpc::CreateChannel(
      "127.0.0.1:" + std::to_string(srv->port()), grpc::InsecureChannelCredentials()));
  v1::PlanSearchRequest request;
  request.set_map("home");
  request.add_targets("glasses");
  request.add_targets("keys");
  request.mutable_start()->set_x(8.5);
  request.mutable_start()->set_y(6.5);
  request.set_distance(state.range(0) ? v1::PATH : v1::EUCLIDEAN);
  for (auto _ : state) {
    grpc::ClientContext ctx;
    v1::SearchPlan plan;
    if (!stub->PlanSearch(&ctx, request, &plan).ok()) state.SkipWithError("PlanSearch failed");
  }
  srv->Shutdown();
}
BENCHMARK(BM_PlanSearchArenaGrpc)->ArgName("path")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
