#pragma once
// WatchSearch on gRPC's completion-queue API: a stream holds no thread while it waits. It
// subscribes to the search's feed and writes one event at a time (the next once the last is
// sent), from the feed when it holds it and from SQLite for a catch-up; a stream that has
// everything waits for the feed's next news, and takes the event the news brings when it is the
// next one.
//
// Not the callback API: in gRPC 1.51 a server with any callback method polls through a
// fallback queue whose threads sleep 100 ms after each idle second, and a sync call whose bytes
// such a thread had just read waited out the sleep (every unary method's maximum latency was
// 100 ms). WatchStreams runs its own queue's threads, which never sleep.

#include <grpcpp/grpcpp.h>

#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "seekd/server/auth.hpp"
#include "seekd/server/event_log.hpp"
#include "seekd/v1/search.grpc.pb.h"

namespace seekd::server {

// Raw bytes in and out, so that a request that does not parse is refused here, by name, not
// answered INTERNAL by gRPC where no interceptor sees it.
using WatchService = v1::SearchService::WithRawMethod_WatchSearch<v1::SearchService::Service>;

class WatchStream;

// The queue WatchSearch's streams complete on and its threads. Start after the server is built
// (it asks for the first call); Stop after the server has shut down (no call is left).
class WatchStreams {
 public:
  WatchStreams(WatchService& service, std::unique_ptr<grpc::ServerCompletionQueue> cq,
               storage::Database& db, EventLog& log, TokenRegistry& tokens);
  ~WatchStreams() { Stop(); }
  WatchStreams(const WatchStreams&) = delete;
  WatchStreams& operator=(const WatchStreams&) = delete;

  void Start(int threads);
  void Stop();

 private:
  friend class WatchStream;
  void Accept();  // a new stream waits for the next call, unless stopping
  void Serve();   // one thread's loop over the queue

  WatchService& service_;
  std::unique_ptr<grpc::ServerCompletionQueue> cq_;
  storage::Database& db_;
  EventLog& log_;
  TokenRegistry& tokens_;
  std::mutex accept_mutex_;  // no call is asked for once the queue is shut down
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

class WatchStream final : public FeedSubscriber {
 public:
  // What a completion on the queue was for.
  struct Tag {
    enum Kind { kAccepted, kWritten, kFinished, kDone } kind;
    WatchStream* stream;
  };
  explicit WatchStream(WatchStreams& streams);
  void On(Tag::Kind kind, bool ok);  // from the queue's threads
  void OnFeed(const EventLog::EventPtr& event) override;

 private:
  std::shared_ptr<EventLog::Subscription> Begin();  // under mutex_: the call has come
  void PumpLocked();                     // under mutex_: writes the next event, ends, or waits
  std::int64_t Known() const;            // under mutex_: the last sequence written or read
  std::optional<grpc::Status> Refill();  // under mutex_: more events, or why there are none
  void End(const grpc::Status& status);  // under mutex_
  void Written(bool ok);                 // under mutex_
  bool Over() const;                     // under mutex_: gRPC is done with the stream

  WatchStreams& streams_;
  grpc::ServerContext context_;
  grpc::ByteBuffer request_bytes_;
  v1::WatchSearchRequest request_;
  grpc::ServerAsyncWriter<grpc::ByteBuffer> writer_;
  grpc::ByteBuffer write_bytes_;
  Tag accepted_{Tag::kAccepted, this}, written_{Tag::kWritten, this},
      finished_{Tag::kFinished, this}, done_{Tag::kDone, this};
  std::string search_id_;
  Caller caller_;
  std::shared_ptr<EventLog::Subscription> subscription_;  // from Begin, when the search exists
  std::mutex mutex_;
  std::int64_t last_ = 0;                   // the last sequence written
  std::deque<EventLog::EventPtr> pending_;  // read, not yet written
  EventLog::EventPtr writing_;              // being written
  bool ended_ = false;                      // Finish asked for
  bool finish_done_ = false, call_done_ = false, deleting_ = false;
};

}  // namespace seekd::server
