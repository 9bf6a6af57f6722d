// seekd-loadgen: a load generator for seekd's gRPC API, in the manner of ghz. It keeps
// `concurrency` calls in flight (gRPC's callback client API: no thread per call) for a warm-up
// and then a measured duration, and reports the calls' latency histogram as text and JSON.
//
//   seekd-loadgen --target 127.0.0.1:50051 --method ListMaps -c 16 -d 10 -w 2
//   seekd-loadgen --method WatchSearch --search search-1 --watchers 1000 -d 20
//   seekd-loadgen --method Searches --robots sim-1,sim-2 -d 10
//
// Unary methods: ListMaps, GetMap, ListLocations, PlanSearch, CreateObject, SetPrior.
// WatchSearch opens `watchers` streams on one search and measures each event's delivery delay
// (arrival minus the event's time, which seekd sets just before storing it). Searches runs one
// search after another on each robot (time_scale 0 robots) and counts searches and events.

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "load_common.hpp"
#include "seekd/v1/locations.grpc.pb.h"
#include "seekd/v1/maps.grpc.pb.h"
#include "seekd/v1/objects.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"

namespace seekd::load {
namespace {

using Clock = std::chrono::steady_clock;

// One asynchronous call: starts it with a fresh context and calls `done` with its status.
using AsyncCall = std::function<void(grpc::ClientContext*, std::function<void(grpc::Status)>)>;

using Done = std::function<void(grpc::Status)>;

// `invoke(ctx, request, response, done)` starts the stub's callback-API call.
template <typename Request, typename Response, typename Invoke>
AsyncCall MakeCall(Invoke invoke, std::function<void(Request&)> fill) {
  return [invoke, fill](grpc::ClientContext* ctx, Done done) {
    auto request = std::make_shared<Request>();
    auto response = std::make_shared<Response>();
    fill(*request);
    invoke(ctx, request.get(), response.get(),
           [request, response, done](const grpc::Status& s) { done(s); });
  };
}

#define SEEKD_ASYNC(stub, Method) \
  [p = (stub)](auto* ctx, auto* req, auto* resp, Done d) { p->async()->Method(ctx, req, resp, d); }

struct Stubs {
  std::unique_ptr<v1::MapService::Stub> maps;
  std::unique_ptr<v1::LocationService::Stub> locations;
  std::unique_ptr<v1::ObjectService::Stub> objects;
  std::unique_ptr<v1::SearchService::Stub> searches;
  explicit Stubs(const std::shared_ptr<grpc::Channel>& ch)
      : maps(v1::MapService::NewStub(ch)),
        locations(v1::LocationService::NewStub(ch)),
        objects(v1::ObjectService::NewStub(ch)),
        searches(v1::SearchService::NewStub(ch)) {}
};

Result<AsyncCall> UnaryCall(Stubs& s, const Options& o) {
  using namespace v1;
  const std::string map = o.map;
  static std::atomic<long> serial{0};
  if (o.method == "ListMaps") {
    return MakeCall<ListMapsRequest, ListMapsResponse>(SEEKD_ASYNC(s.maps.get(), ListMaps),
                                                       [](ListMapsRequest&) {});
  }
  if (o.method == "GetMap") {
    return MakeCall<GetMapRequest, Map>(SEEKD_ASYNC(s.maps.get(), GetMap),
                                        [map](GetMapRequest& r) { r.set_map(map); });
  }
  if (o.method == "ListLocations") {
    return MakeCall<ListLocationsRequest, ListLocationsResponse>(
        SEEKD_ASYNC(s.locations.get(), ListLocations),
        [map](ListLocationsRequest& r) { r.set_map(map); });
  }
  if (o.method == "PlanSearch") {
    const bool expected = o.cost == "EXPECTED_TIME";
    const auto targets = o.targets;
    return MakeCall<PlanSearchRequest, SearchPlan>(
        SEEKD_ASYNC(s.searches.get(), PlanSearch), [map, expected, targets](PlanSearchRequest& r) {
          r.set_map(map);
          for (const auto& t : targets) r.add_targets(t);
          r.mutable_start()->set_x(8.5);
          r.mutable_start()->set_y(6.5);
          r.set_cost_function(expected ? EXPECTED_TIME : NORMAL);
        });
  }
  if (o.method == "CreateObject") {
    const std::string prefix = o.prefix;
    return MakeCall<CreateObjectRequest, Object>(
        SEEKD_ASYNC(s.objects.get(), CreateObject),
        [prefix](CreateObjectRequest& r) { r.set_name(prefix + std::to_string(++serial)); });
  }
  if (o.method == "SetPrior") {
    const auto locations = o.locations;
    const std::string object = o.targets.empty() ? "glasses" : o.targets.front();
    return MakeCall<SetPriorRequest, Prior>(SEEKD_ASYNC(s.objects.get(), SetPrior),
                                            [locations, object](SetPriorRequest& r) {
                                              const long n = ++serial;
                                              r.set_location_id(locations[n % locations.size()]);
                                              r.set_object(object);
                                              r.set_category(static_cast<PriorCategory>(1 + n % 4));
                                            });
  }
  return Status::InvalidArgument("unknown method '" + o.method + "'");
}

// Keeps one call in flight per slot until the end; records latencies after the warm-up.
class UnaryRun {
 public:
  UnaryRun(std::vector<AsyncCall> calls, const Options& o) : calls_(std::move(calls)), o_(o) {}

  Report Run() {
    begin_ = Clock::now();
    measure_from_ = begin_ + Seconds(o_.warmup_s);
    end_ = measure_from_ + Seconds(o_.duration_s);
    outstanding_ = o_.concurrency;
    for (int i = 0; i < o_.concurrency; ++i) Issue(i);
    std::unique_lock lock(mutex_);
    finished_.wait(lock, [&] { return outstanding_ == 0; });
    Report r = MakeReport(o_.method, o_.concurrency, o_.duration_s, latencies_ms_, errors_);
    r.first_error = first_error_;
    return r;
  }

 private:
  static Clock::duration Seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }

  void Issue(int slot) {
    auto ctx = std::make_shared<grpc::ClientContext>();
    Prepare(*ctx, o_, 30);
    const auto started = Clock::now();
    calls_[slot % calls_.size()](
        ctx.get(), [this, slot, ctx, started](grpc::Status s) { Done(slot, started, s); });
  }

  void Done(int slot, Clock::time_point started, const grpc::Status& s) {
    const auto now = Clock::now();
    if (started >= measure_from_ && now <= end_) Record(now - started, s);
    if (now < end_) return Issue(slot);
    std::scoped_lock lock(mutex_);
    if (--outstanding_ == 0) finished_.notify_all();
  }

  void Record(Clock::duration took, const grpc::Status& s) {
    std::scoped_lock lock(mutex_);
    if (!s.ok()) {
      if (errors_++ == 0) first_error_ = s.error_message();
      return;
    }
    latencies_ms_.push_back(std::chrono::duration<double, std::milli>(took).count());
  }

  std::vector<AsyncCall> calls_;
  const Options& o_;
  Clock::time_point begin_, measure_from_, end_;
  std::mutex mutex_;
  std::condition_variable finished_;
  int outstanding_ = 0;
  std::vector<double> latencies_ms_;
  long errors_ = 0;
  std::string first_error_;
};

Result<Report> RunUnary(const Options& o) {
  std::vector<std::unique_ptr<Stubs>> stubs;
  std::vector<AsyncCall> calls;
  for (int i = 0; i < std::max(1, o.connections); ++i) {
    stubs.push_back(std::make_unique<Stubs>(OpenChannel(o, i)));
    SEEKD_ASSIGN_OR_RETURN(auto call, UnaryCall(*stubs.back(), o));
    calls.push_back(std::move(call));
  }
  return UnaryRun(std::move(calls), o).Run();
}

}  // namespace
}  // namespace seekd::load

namespace seekd::load {
namespace {

Result<Report> Dispatch(const Options& o) {
  if (o.method == "WatchSearch") return RunWatch(o);
  if (o.method == "Searches") return RunSearches(o);
  return RunUnary(o);
}

}  // namespace
}  // namespace seekd::load

int main(int argc, char** argv) {
  seekd::load::Options o;
  CLI::App app{"seekd-loadgen: load for seekd's gRPC API, with latency percentiles"};
  seekd::load::AddFlags(app, o);
  CLI11_PARSE(app, argc, argv);
  auto report = seekd::load::Dispatch(o);
  if (!report.ok()) {
    std::cerr << "seekd-loadgen: " << report.status().message() << "\n";
    return 2;
  }
  return seekd::load::Print(*report, o) ? 0 : 1;
}
