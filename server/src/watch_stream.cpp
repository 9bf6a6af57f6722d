#include "watch_stream.hpp"

#include <spdlog/spdlog.h>

#include "seekd/storage/search_repository.hpp"
#include "status_mapping.hpp"

namespace seekd::server {
namespace {

// A WatchSearch refused before it starts.
class Refused final : public grpc::ServerWriteReactor<v1::SearchEvent> {
 public:
  explicit Refused(const grpc::Status& why) { Finish(why); }
  void OnDone() override { delete this; }
};

constexpr int kBatch = 64;  // events read at a time

}  // namespace

WatchStream::WatchStream(std::string search_id, std::int64_t after, Caller caller,
                         storage::Database& db, EventLog& log, TokenRegistry& tokens)
    : search_id_(std::move(search_id)),
      caller_(std::move(caller)),
      db_(db),
      log_(log),
      tokens_(tokens),
      subscription_(EventLog::MakeSubscription(search_id_, this)),
      last_(after) {}

grpc::ServerWriteReactor<v1::SearchEvent>* WatchStream::Start(grpc::CallbackServerContext* context,
                                                              const v1::WatchSearchRequest& request,
                                                              storage::Database& db, EventLog& log,
                                                              TokenRegistry& tokens) {
  if (request.after_sequence() < 0) {
    return new Refused(ToGrpc(Status::InvalidArgument("after_sequence must not be negative")));
  }
  auto search = storage::SearchRepository(db).Get(request.id());
  if (!search.ok()) {
    return new Refused(ToGrpc(search.status()));
  }
  auto* stream = new WatchStream(search->id, request.after_sequence(), tokens.CallerOf(*context),
                                 db, log, tokens);
  // Subscribed before the first read, so no event stored meanwhile goes unannounced. Every
  // look from outside gRPC's reactions (this first one, the feed's news) runs under the
  // subscription's lock, which OnDone takes before the stream is deleted.
  log.Subscribe(stream->subscription_);
  log.Poke(stream->subscription_);
  return stream;
}

void WatchStream::OnFeed(const EventLog::EventPtr& event) {
  std::scoped_lock lock(mutex_);
  // The next event, told as it is stored: no need to look it up in the log. Any other (a gap
  // after a catch-up, one already read) is left to Refill, which reads after what was written.
  if (event && event->sequence() == Known() + 1) pending_.push_back(event);
  PumpLocked();
}

std::int64_t WatchStream::Known() const {
  if (!pending_.empty()) return pending_.back()->sequence();
  return writing_ ? writing_->sequence() : last_;
}

void WatchStream::Pump() {
  std::scoped_lock lock(mutex_);
  PumpLocked();
}

void WatchStream::PumpLocked() {
  if (ended_ || writing_) return;
  if (tokens_.IsRevoked(caller_.token_id)) {
    spdlog::info("search {}: watcher {} ended: its token was revoked", search_id_, caller_.name);
    return End(grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                            "token " + Quoted(caller_.name) + " has been revoked"));
  }
  if (pending_.empty()) {
    if (auto why = Refill()) return End(*why);
    if (pending_.empty()) return;  // everything is sent: the feed's next news wakes us
  }
  writing_ = std::move(pending_.front());
  pending_.pop_front();
  StartWrite(writing_.get());
}

std::optional<grpc::Status> WatchStream::Refill() {
  auto batch = log_.Next(search_id_, last_, kBatch);
  if (!batch.ok()) return ToGrpc(batch.status());
  pending_.assign(batch->events.begin(), batch->events.end());
  if (!pending_.empty()) return std::nullopt;
  // Every stored event is sent; a search that can store no more ends its watchers.
  if (auto halted = log_.Halted(search_id_)) return ToGrpc(*halted);
  if (batch->live) return std::nullopt;
  // Not running here (or not yet): it may be over without a FINISHED event (refused at start).
  auto now = storage::SearchRepository(db_).Get(search_id_);
  if (now.ok() && storage::IsFinal(now->state) && now->last_sequence <= last_) {
    return grpc::Status::OK;
  }
  return std::nullopt;
}

void WatchStream::OnWriteDone(bool ok) {
  std::scoped_lock lock(mutex_);
  const EventLog::EventPtr sent = std::move(writing_);
  if (!ok) return End(grpc::Status(grpc::StatusCode::CANCELLED, "the watcher went away"));
  last_ = sent->sequence();
  if (sent->kind() == v1::SearchEvent::FINISHED) return End(grpc::Status::OK);
  PumpLocked();
}

void WatchStream::OnCancel() {
  std::scoped_lock lock(mutex_);
  // A write in flight ends with OnWriteDone(false), which ends the stream.
  if (!writing_) End(grpc::Status(grpc::StatusCode::CANCELLED, "the watcher went away"));
}

void WatchStream::End(const grpc::Status& status) {
  if (ended_) return;
  ended_ = true;
  Finish(status);
}

// gRPC calls OnDone after every reaction has returned; Unsubscribe waits for any look from
// outside them, so nothing runs in the stream once it is deleted.
void WatchStream::OnDone() {
  log_.Unsubscribe(subscription_);
  delete this;
}

}  // namespace seekd::server
