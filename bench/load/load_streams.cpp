// The load generator's streaming runs: many watchers on one search, and searches back to back.

#include <google/protobuf/util/time_util.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "load_common.hpp"
#include "seekd/v1/search.grpc.pb.h"

namespace seekd::load {
namespace {

using Clock = std::chrono::system_clock;
using google::protobuf::util::TimeUtil;

double MsSince(const google::protobuf::Timestamp& t, Clock::time_point now) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch());
  return (ns.count() - TimeUtil::TimestampToNanoseconds(t)) / 1e6;
}

// What all watchers share: the window and the delays measured in it.
struct WatchTally {
  Clock::time_point measure_from, end;
  std::mutex mutex;
  std::condition_variable all_done;
  std::vector<double> delays_ms;
  long live = 0;
  long ended_early = 0;  // streams the server ended before the window's end
  long failed = 0;       // ... of them with an error
  std::string first_error;
};

// One WatchSearch stream: records each event's delay while the window is open.
class Watcher : public grpc::ClientReadReactor<v1::SearchEvent> {
 public:
  Watcher(v1::SearchService::Stub* stub, const Options& o, std::int64_t after, WatchTally& tally)
      : tally_(tally) {
    Prepare(ctx_, o, 0);
    request_.set_id(o.search);
    request_.set_after_sequence(after);
    stub->async()->WatchSearch(&ctx_, &request_, this);
    StartRead(&event_);
    StartCall();
  }
  void Cancel() { ctx_.TryCancel(); }

  void OnReadDone(bool ok) override {
    if (!ok) return;
    const auto now = Clock::now();
    const auto created = Clock::time_point(std::chrono::duration_cast<Clock::duration>(
        std::chrono::nanoseconds(TimeUtil::TimestampToNanoseconds(event_.time()))));
    if (created >= tally_.measure_from && now <= tally_.end) {
      std::scoped_lock lock(tally_.mutex);
      tally_.delays_ms.push_back(MsSince(event_.time(), now));
    }
    StartRead(&event_);
  }

  void OnDone(const grpc::Status& s) override {
    std::scoped_lock lock(tally_.mutex);
    if (Clock::now() < tally_.end) {
      ++tally_.ended_early;
      if (!s.ok() && tally_.failed++ == 0) tally_.first_error = s.error_message();
    }
    if (--tally_.live == 0) tally_.all_done.notify_all();
  }

 private:
  WatchTally& tally_;
  grpc::ClientContext ctx_;
  v1::WatchSearchRequest request_;
  v1::SearchEvent event_;
};

Result<std::int64_t> LastSequence(v1::SearchService::Stub& stub, const Options& o) {
  grpc::ClientContext ctx;
  Prepare(ctx, o, 10);
  v1::GetSearchRequest request;
  request.set_id(o.search);
  v1::Search search;
  grpc::Status s = stub.GetSearch(&ctx, request, &search);
  if (!s.ok()) return Status::Unavailable("GetSearch " + o.search + ": " + s.error_message());
  return search.last_sequence();
}

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

Result<Report> RunWatch(const Options& o) {
  if (o.search.empty()) return Status::InvalidArgument("WatchSearch needs --search");
  std::vector<std::unique_ptr<v1::SearchService::Stub>> stubs;
  for (int i = 0; i < o.connections; ++i)
    stubs.push_back(v1::SearchService::NewStub(OpenChannel(o, i)));
  SEEKD_ASSIGN_OR_RETURN(auto after, LastSequence(*stubs.front(), o));
  const ProcessSample before = SampleProcess(o.server_pid);
  WatchTally tally;
  tally.measure_from = Clock::now() + Seconds(o.warmup_s);
  tally.end = tally.measure_from + Seconds(o.duration_s);
  tally.live = o.watchers;
  std::vector<std::unique_ptr<Watcher>> watchers;
  for (int i = 0; i < o.watchers; ++i) {
    watchers.push_back(std::make_unique<Watcher>(stubs[i % stubs.size()].get(), o, after, tally));
  }
  std::this_thread::sleep_until(tally.measure_from);
  const ProcessSample during = SampleProcess(o.server_pid);
  std::this_thread::sleep_until(tally.end);
  const ProcessSample after_window = SampleProcess(o.server_pid);
  for (auto& w : watchers) w->Cancel();
  std::unique_lock lock(tally.mutex);
  tally.all_done.wait(lock, [&] { return tally.live == 0; });
  Report r = MakeReport("WatchSearch", o.watchers, o.duration_s, tally.delays_ms, tally.failed);
  r.first_error = tally.first_error;
  r.extra = {{"watchers", o.watchers},
             {"streams_ended_early", tally.ended_early},
             {"events_per_watcher", static_cast<double>(r.count) / o.watchers},
             {"server_threads_before", before.threads},
             {"server_threads_during", during.threads},
             {"server_rss_mb_before", before.rss_mb},
             {"server_rss_mb_during", during.rss_mb},
             {"server_cpu_s", after_window.cpu_s - during.cpu_s}};
  return r;
}

namespace {

struct SearchTally {
  std::mutex mutex;
  std::vector<double> durations_ms;
  long events = 0;
  long errors = 0;
  std::string first_error;
};

void Fail(SearchTally& tally, const std::string& why) {
  std::scoped_lock lock(tally.mutex);
  if (tally.errors++ == 0) tally.first_error = why;
}

// One search on `robot` from start to FINISHED; counts what ended inside the window.
bool SearchOnce(v1::SearchService::Stub& stub, const Options& o, const std::string& robot,
                Clock::time_point measure_from, SearchTally& tally) {
  v1::StartSearchRequest start;
  start.set_map(o.map);
  for (const auto& t : o.targets) start.add_targets(t);
  start.set_robot(robot);
  start.mutable_start()->set_x(8.5);
  start.mutable_start()->set_y(6.5);
  v1::Search search;
  grpc::ClientContext start_ctx;
  Prepare(start_ctx, o, 10);
  const auto started = Clock::now();
  if (grpc::Status s = stub.StartSearch(&start_ctx, start, &search); !s.ok()) {
    Fail(tally, "StartSearch on " + robot + ": " + s.error_message());
    return false;
  }
  grpc::ClientContext watch_ctx;
  Prepare(watch_ctx, o, 120);
  v1::WatchSearchRequest watch;
  watch.set_id(search.id());
  auto reader = stub.WatchSearch(&watch_ctx, watch);
  v1::SearchEvent e;
  long events = 0;
  while (reader->Read(&e)) ++events;
  if (grpc::Status s = reader->Finish(); !s.ok() || e.kind() != v1::SearchEvent::FINISHED) {
    Fail(tally, "WatchSearch " + search.id() + ": " + s.error_message());
    return false;
  }
  if (started < measure_from) return true;
  std::scoped_lock lock(tally.mutex);
  tally.durations_ms.push_back(
      std::chrono::duration<double, std::milli>(Clock::now() - started).count());
  tally.events += events;
  return true;
}

}  // namespace

Result<Report> RunSearches(const Options& o) {
  if (o.robots.empty()) return Status::InvalidArgument("Searches needs --robots");
  auto stub = v1::SearchService::NewStub(OpenChannel(o, 0));
  const auto measure_from = Clock::now() + Seconds(o.warmup_s);
  const auto end = measure_from + Seconds(o.duration_s);
  SearchTally tally;
  const ProcessSample before = SampleProcess(o.server_pid);
  {
    std::vector<std::jthread> searchers;
    for (const auto& robot : o.robots) {
      searchers.emplace_back([&, robot] {
        while (Clock::now() < end && SearchOnce(*stub, o, robot, measure_from, tally)) {
        }
      });
    }
  }
  const double took = std::chrono::duration<double>(Clock::now() - measure_from).count();
  const ProcessSample after = SampleProcess(o.server_pid);
  Report r = MakeReport("Searches", static_cast<int>(o.robots.size()), took, tally.durations_ms,
                        tally.errors);
  r.first_error = tally.first_error;
  r.extra = {{"searches_per_s", r.rate_per_s},
             {"events", tally.events},
             {"events_per_s", tally.events / took},
             {"server_cpu_s", after.cpu_s - before.cpu_s}};
  return r;
}

}  // namespace seekd::load
