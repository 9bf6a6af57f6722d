// Events stored per second (issue 16): `appenders` threads, each appending to its own search's
// log as a search does (one event at a time, waiting for its commit), on a real SQLite file
// with synchronous=FULL. Group commit lets the events that arrive during a commit share the next.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <thread>
#include <vector>

#include "seekd/server/event_log.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/storage/search_repository.hpp"
#include "test_support.hpp"

namespace seekd {
namespace {

void BM_AppendEvents(benchmark::State& state) {
  const int appenders = static_cast<int>(state.range(0));
  constexpr int kPerAppender = 400;
  testing::TempDir dir;
  auto db = storage::Database::Open(dir.path() / "seekd.db", storage::SeekdMigrations()).value();
  storage::NewMap map;
  map.name = "arena";
  map.yaml_text = testing::ReadFile(testing::ReferenceData("arena.yaml"));
  map.image = testing::ReadFile(testing::ReferenceData("arena.pgm"));
  map.yaml = maps::ParseMapYaml(map.yaml_text).value();
  map.grid = maps::DecodeMapImage(map.yaml, map.image).value();
  const auto map_id = storage::MapRepository(*db).Create(map).value().id;
  std::vector<std::string> searches;
  for (int i = 0; i < appenders; ++i) {
    searches.push_back(
        storage::SearchRepository(*db)
            .Create(
                {map_id, "sim-" + std::to_string(i), {"keys"}, "step-by-step", "normal", "{}", ""})
            .value()
            .id);
  }
  server::EventLog log(*db);
  long stored = 0;
  for (auto _ : state) {
    std::vector<std::jthread> threads;
    for (int i = 0; i < appenders; ++i) {
      threads.emplace_back([&, i] {
        for (int k = 0; k < kPerAppender; ++k) {
          v1::SearchEvent e;
          e.set_kind(v1::SearchEvent::POSE);
          e.set_message("pose update");
          if (!log.Append(searches[i], e).ok()) std::abort();
        }
      });
    }
    threads.clear();
    stored += static_cast<long>(appenders) * kPerAppender;
  }
  state.counters["events_per_s"] =
      benchmark::Counter(static_cast<double>(stored), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AppendEvents)->Arg(1)->Arg(20)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace seekd

BENCHMARK_MAIN();
