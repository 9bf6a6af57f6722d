// The baseline for seekd's load figures: a minimal gRPC C++ server with the same service APIs
// and every server setting seekd has: the process's (seekd::vision::KeepFrameBuffers' heap
// thresholds, server::ApplyProcessSettings: the health service, reflection, Abseil's
// lock-order checks off) and the builder's (server::ApplyBuilderSettings: 32 waiting threads,
// no SO_REUSEPORT, the same message limits), from the very functions seekd calls. What it
// lacks is seekd's work: its interceptors (status guard, audit), access checks, storage and
// caches. Its MapService returns one constant reply, the reference home as seekd lists it:
// seekd's ListMaps/GetMap throughput is reported as a share of this server's. Its
// SearchService (with --feed) tells every WatchSearch stream one constant POSE event (of the
// size seekd sends) --events-per-s times a second, stamped as it is told, nothing stored: what
// gRPC alone costs a fan-out on this machine, beside seekd's watchers' delays, at the rate
// seekd's watchers were sent. Both are measured by the same load generator in the same run.
//
//   seekd-baseline-server --listen 127.0.0.1:50061 [--feed [--events-per-s 4]]

#include <google/protobuf/util/time_util.h>
#include <grpcpp/grpcpp.h>
#include <pthread.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <deque>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "seekd/server/grpc_settings.hpp"
#include "seekd/v1/maps.grpc.pb.h"
#include "seekd/vision/memory.hpp"
#include "seekd/v1/search.grpc.pb.h"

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

using Event = std::shared_ptr<const seekd::v1::SearchEvent>;
class ConstantFeed;

// One WatchSearch stream: writes the events it is told, one at a time.
class FeedStream final : public grpc::ServerWriteReactor<seekd::v1::SearchEvent> {
 public:
  explicit FeedStream(ConstantFeed& feed) : feed_(feed) {}
  void Tell(const Event& event) {
    std::scoped_lock lock(mutex_);
    pending_.push_back(event);
    WriteNext();
  }
  void OnWriteDone(bool ok) override {
    std::scoped_lock lock(mutex_);
    writing_.reset();
    if (!ok) return End();
    WriteNext();
  }
  void OnCancel() override {
    std::scoped_lock lock(mutex_);
    if (!writing_) End();  // a write in flight ends with OnWriteDone(false)
  }
  void OnDone() override;

 private:
  void End() {  // under mutex_
    if (ended_) return;
    ended_ = true;
    Finish(grpc::Status::CANCELLED);
  }
  void WriteNext() {  // under mutex_
    if (ended_ || writing_ || pending_.empty()) return;
    writing_ = std::move(pending_.front());
    pending_.pop_front();
    StartWrite(writing_.get());
  }
  ConstantFeed& feed_;
  std::mutex mutex_;
  std::deque<Event> pending_;
  Event writing_;
  bool ended_ = false;
};

class ConstantFeed final : public seekd::v1::SearchService::CallbackService {
 public:
  explicit ConstantFeed(double events_per_s)
      : period_(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double>(1.0 / events_per_s))),
        ticker_([this](std::stop_token stop) { Tick(stop); }) {}
  grpc::ServerUnaryReactor* GetSearch(grpc::CallbackServerContext* context,
                                      const seekd::v1::GetSearchRequest* request,
                                      seekd::v1::Search* response) override {
    response->set_id(request->id());
    response->set_last_sequence(0);
    grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
    reactor->Finish(grpc::Status::OK);
    return reactor;
  }
  grpc::ServerWriteReactor<seekd::v1::SearchEvent>* WatchSearch(
      grpc::CallbackServerContext*, const seekd::v1::WatchSearchRequest*) override {
    auto* stream = new FeedStream(*this);
    std::scoped_lock lock(mutex_);
    streams_.insert(stream);
    return stream;
  }
  void Forget(FeedStream* stream) {
    std::scoped_lock lock(mutex_);
    streams_.erase(stream);
  }

 private:
  // events_per_s events a second, on a fixed schedule (the load study passes the rate seekd's
  // watchers were sent in the same run, so that both rows fan out the same load).
  void Tick(const std::stop_token& stop) {
    seekd::v1::SearchEvent event;
    event.set_search_id("search-4");
    event.set_kind(seekd::v1::SearchEvent::POSE);
    event.set_location_id("loc-7");
    event.set_location_name("kitchen table");
    event.mutable_robot_pose()->set_x(3.21);
    event.mutable_robot_pose()->set_y(4.56);
    event.mutable_robot_pose()->set_yaw(1.23);
    auto next = std::chrono::steady_clock::now();
    while (!stop.stop_requested()) {
      next += period_;
      std::this_thread::sleep_until(next);
      event.set_sequence(event.sequence() + 1);
      event.set_elapsed_s(static_cast<double>(event.sequence()) *
                          std::chrono::duration<double>(period_).count());
      const auto now = std::chrono::system_clock::now().time_since_epoch();
      *event.mutable_time() = google::protobuf::util::TimeUtil::NanosecondsToTimestamp(
          std::chrono::duration_cast<std::chrono::nanoseconds>(now).count());
      const auto told = std::make_shared<const seekd::v1::SearchEvent>(event);
      std::scoped_lock lock(mutex_);
      for (FeedStream* stream : streams_) stream->Tell(told);
    }
  }
  std::mutex mutex_;
  std::set<FeedStream*> streams_;
  const std::chrono::nanoseconds period_;
  std::jthread ticker_;  // the last member: stops before the streams' set goes
};

void FeedStream::OnDone() {
  feed_.Forget(this);
  delete this;
}

}  // namespace

int main(int argc, char** argv) {
  std::string listen = "127.0.0.1:50061";
  CLI::App app{"seekd-baseline-server: constant replies and events, the load figures' baseline"};
  bool with_feed = false;
  double events_per_s = 4;
  app.add_option("--listen", listen, "address to listen on");
  app.add_flag("--feed", with_feed,
               "also serve the SearchService feed for WatchSearch (gRPC's callback API, whose "
               "threads change the unary figures: run the unary baseline without it)");
  app.add_option("--events-per-s", events_per_s, "the feed's events a second, to every watcher")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // SIGINT and SIGTERM are waited for below, not handled: blocked before gRPC starts threads.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  seekd::vision::KeepFrameBuffers();
  seekd::server::ApplyProcessSettings();
  ConstantMaps maps;
  std::optional<ConstantFeed> feed;
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(listen, grpc::InsecureServerCredentials(), &port);
  seekd::server::ApplyBuilderSettings(builder, seekd::server::kDefaultMaxMessageBytes);
  builder.RegisterService(&maps);
  if (with_feed) builder.RegisterService(&feed.emplace(events_per_s));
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
