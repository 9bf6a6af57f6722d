#pragma once
// WatchSearch on gRPC's callback API: a stream holds no thread while it waits. It subscribes to
// the search's feed and writes one event at a time (the next once the last is sent), from the
// feed when it holds it and from SQLite for a catch-up; a stream that has everything waits for
// the feed's next news, and takes the event the news brings when it is the next one.

#include <grpcpp/grpcpp.h>

#include <deque>
#include <mutex>

#include "seekd/server/auth.hpp"
#include "seekd/server/event_log.hpp"
#include "seekd/v1/search.pb.h"

namespace seekd::server {

class WatchStream final : public grpc::ServerWriteReactor<v1::SearchEvent>, FeedSubscriber {
 public:
  // Starts the stream; it deletes itself once gRPC is done with it.
  static grpc::ServerWriteReactor<v1::SearchEvent>* Start(grpc::CallbackServerContext* context,
                                                          const v1::WatchSearchRequest& request,
                                                          storage::Database& db, EventLog& log,
                                                          TokenRegistry& tokens);

  void OnFeed(const EventLog::EventPtr& event) override;
  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

 private:
  WatchStream(std::string search_id, std::int64_t after, Caller caller, storage::Database& db,
              EventLog& log, TokenRegistry& tokens);
  void Pump();
  void PumpLocked();           // under mutex_: writes the next event, or ends the stream, or waits
  std::int64_t Known() const;  // under mutex_: the last sequence written, being written or read
  std::optional<grpc::Status> Refill();  // under mutex_: more events, or why there are none
  void End(const grpc::Status& status);  // under mutex_

  const std::string search_id_;
  const Caller caller_;
  storage::Database& db_;
  EventLog& log_;
  TokenRegistry& tokens_;
  std::shared_ptr<EventLog::Subscription> subscription_;
  std::mutex mutex_;
  std::int64_t last_;                       // the last sequence written
  std::deque<EventLog::EventPtr> pending_;  // read, not yet written
  EventLog::EventPtr writing_;              // being written
  bool ended_ = false;
};

}  // namespace seekd::server
