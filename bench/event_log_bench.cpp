// Events stored per second: `appenders` threads, each storing to its own search's
// log, on a real SQLite file with synchronous=FULL. Group commit lets the events that arrive
// during a commit share the next. BM_AppendEvents: each event waits for its commit.
// BM_PostEvents: as a search stores them, `per_motion` events posted and then a flush (a search
// waits for its events only before it moves the robot).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <thread>
#include <vector>

#include "seekd/server/event_log.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/storage/search_repository.hpp"
#include "seekd/vision/memory.hpp"
#include "test_support.hpp"

namespace seekd {
namespace {

struct Searches {
  testing::TempDir dir;
  std::unique_ptr<storage::Database> db;
  std::vector<std::string> ids;

  explicit Searches(int n) {
    db = storage::Database::Open(dir.path() / "seekd.db", storage::SeekdMigrations()).value();
    storage::NewMap map;
    map.name = "arena";
    map.yaml_text = testing::ReadFile(testing::ReferenceData("arena.yaml"));
    map.image = testing::ReadFile(testing::ReferenceData("arena.pgm"));
    map.yaml = maps::ParseMapYaml(map.yaml_text).value();
    map.grid = maps::DecodeMapImage(map.yaml, map.image).value();
    const auto map_id = storage::MapRepository(*db).Create(map).value().id;
    for (int i = 0; i < n; ++i) {
      ids.push_back(storage::SearchRepository(*db)
                        .Create({map_id,
                                 "sim-" + std::to_string(i),
                                 {"keys"},
                                 "step-by-step",
                                 "normal",
                                 "{}",
                                 ""})
                        .value()
                        .id);
    }
  }
};

v1::SearchEvent PoseEvent() {
  v1::SearchEvent e;
  e.set_kind(v1::SearchEvent::POSE);
  e.set_message("pose update");
  return e;
}

// `store(log, search)` stores kPerAppender events of one search; rate over all appenders.
template <typename Store>
void Run(benchmark::State& state, Store store) {
  const int appenders = static_cast<int>(state.range(0));
  constexpr int kPerAppender = 400;
  Searches searches(appenders);
  server::EventLog log(*searches.db);
  long stored = 0;
  for (auto _ : state) {
    std::vector<std::jthread> threads;
    for (int i = 0; i < appenders; ++i) {
      threads.emplace_back([&, i] { store(log, searches.ids[i], kPerAppender); });
    }
    threads.clear();
    stored += static_cast<long>(appenders) * kPerAppender;
  }
  state.counters["events_per_s"] =
      benchmark::Counter(static_cast<double>(stored), benchmark::Counter::kIsRate);
}

void BM_AppendEvents(benchmark::State& state) {
  Run(state, [](server::EventLog& log, const std::string& id, int n) {
    for (int k = 0; k < n; ++k) {
      if (!log.Append(id, PoseEvent()).ok()) std::abort();
    }
  });
}
BENCHMARK(BM_AppendEvents)->Arg(1)->Arg(20)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PostEvents(benchmark::State& state) {
  const int per_motion = static_cast<int>(state.range(1));
  Run(state, [per_motion](server::EventLog& log, const std::string& id, int n) {
    for (int k = 0; k < n; ++k) {
      log.Post(id, PoseEvent());
      if ((k + 1) % per_motion == 0 && !log.Flush(id).ok()) std::abort();
    }
    if (!log.Flush(id).ok()) std::abort();
  });
}
BENCHMARK(BM_PostEvents)
    ->ArgNames({"appenders", "per_motion"})
    ->Args({1, 3})
    ->Args({20, 1})
    ->Args({20, 3})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace seekd

// With seekd's allocator settings (its main sets them): glibc's default returns freed heap
// memory to the kernel at once, and each return flushes every core's TLB, which on this virtual
// machine halves the rate measured.
int main(int argc, char** argv) {
  seekd::vision::KeepFrameBuffers();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
