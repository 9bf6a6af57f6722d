#include "watch_stream.hpp"

#include <spdlog/spdlog.h>

#include "seekd/storage/search_repository.hpp"
#include "status_mapping.hpp"

namespace seekd::server {
namespace {

constexpr int kBatch = 64;  // events read at a time

}  // namespace

WatchStreams::WatchStreams(WatchService& service, std::unique_ptr<grpc::ServerCompletionQueue> cq,
                           storage::Database& db, EventLog& log, TokenRegistry& tokens)
    : service_(service), cq_(std::move(cq)), db_(db), log_(log), tokens_(tokens) {}

void WatchStreams::Start(int threads) {
  Accept();
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { Serve(); });
}

void WatchStreams::Accept() {
  std::scoped_lock lock(accept_mutex_);
  if (stopping_) return;
  new WatchStream(*this);  // it deletes itself once gRPC is done with it
}

// After the server's shutdown every call has ended; the streams still waiting for a call come
// back not ok and go, and the threads end once the queue is drained.
void WatchStreams::Stop() {
  {
    std::scoped_lock lock(accept_mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  cq_->Shutdown();
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void WatchStreams::Serve() {
  void* tag = nullptr;
  bool ok = false;
  while (cq_->Next(&tag, &ok)) {
    auto* t = static_cast<WatchStream::Tag*>(tag);
    t->stream->On(t->kind, ok);
  }
}

WatchStream::WatchStream(WatchStreams& streams) : streams_(streams), writer_(&context_) {
  context_.AsyncNotifyWhenDone(&done_);
  streams_.service_.RequestWatchSearch(&context_, &request_bytes_, &writer_, streams_.cq_.get(),
                                       streams_.cq_.get(), &accepted_);
}

// Every completion comes here; the stream deletes itself after the last one, once no look from
// outside (the feed's news, which Unsubscribe waits for) can run in it.
void WatchStream::On(Tag::Kind kind, bool ok) {
  std::unique_lock lock(mutex_);
  std::shared_ptr<EventLog::Subscription> first_look;
  switch (kind) {
    case Tag::kAccepted:
      if (!ok) {  // the server is shutting down: no call came, and none will
        lock.unlock();
        delete this;
        return;
      }
      streams_.Accept();
      first_look = Begin();
      break;
    case Tag::kWritten:
      Written(ok);
      break;
    case Tag::kFinished:
      finish_done_ = true;
      break;
    case Tag::kDone:
      call_done_ = true;
      // A write in flight ends with kWritten not ok, which ends the stream.
      if (!writing_) End(grpc::Status(grpc::StatusCode::CANCELLED, "the watcher went away"));
      break;
  }
  const bool last = Over() && !deleting_;
  if (last) deleting_ = true;
  lock.unlock();
  // The first look runs as the feed's news does: outside this lock, under the subscription's.
  if (first_look) streams_.log_.Poke(first_look);
  if (!last) return;
  if (subscription_) streams_.log_.Unsubscribe(subscription_);
  delete this;
}

// The call is over, no write is in flight, and a Finish asked for has completed.
bool WatchStream::Over() const { return call_done_ && !writing_ && (finish_done_ || !ended_); }

// The call has come: checks it, and subscribes the stream to the search's feed (before the
// first read, so no event stored meanwhile goes unannounced). Returns the subscription for the
// first look, or null when the call is refused.
std::shared_ptr<EventLog::Subscription> WatchStream::Begin() {
  if (!grpc::SerializationTraits<v1::WatchSearchRequest>::Deserialize(&request_bytes_, &request_)
           .ok()) {
    End(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                     "the request to /seekd.v1.SearchService/WatchSearch does not parse: a text "
                     "field holds bytes that are not UTF-8, or the message is not this method's "
                     "request; send text as UTF-8"));
    return nullptr;
  }
  if (request_.after_sequence() < 0) {
    End(ToGrpc(Status::InvalidArgument("after_sequence must not be negative")));
    return nullptr;
  }
  auto search = storage::SearchRepository(streams_.db_).Get(request_.id());
  if (!search.ok()) {
    End(ToGrpc(search.status()));
    return nullptr;
  }
  search_id_ = search->id;
  caller_ = streams_.tokens_.CallerOf(context_);
  last_ = request_.after_sequence();
  subscription_ = EventLog::MakeSubscription(search_id_, this);
  streams_.log_.Subscribe(subscription_);
  return subscription_;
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

void WatchStream::PumpLocked() {
  if (ended_ || writing_) return;
  if (streams_.tokens_.IsRevoked(caller_.token_id)) {
    SPDLOG_INFO("search {}: watcher {} ended: its token was revoked", search_id_, caller_.name);
    return End(grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                            "token " + Quoted(caller_.name) + " has been revoked"));
  }
  if (pending_.empty()) {
    if (auto why = Refill()) return End(*why);
    if (pending_.empty()) return;  // everything is sent: the feed's next news wakes us
  }
  writing_ = std::move(pending_.front());
  pending_.pop_front();
  bool own = false;
  write_bytes_.Clear();  // the last write's bytes are gRPC's own copy by now
  if (!grpc::SerializationTraits<v1::SearchEvent>::Serialize(*writing_, &write_bytes_, &own).ok()) {
    writing_.reset();
    return End(grpc::Status(grpc::StatusCode::INTERNAL, "an event of " + search_id_ +
                                                            " could not be serialised"));
  }
  writer_.Write(write_bytes_, &written_);
}

std::optional<grpc::Status> WatchStream::Refill() {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto batch, streams_.log_.Next(search_id_, last_, kBatch));
  pending_.assign(batch.events.begin(), batch.events.end());
  if (!pending_.empty()) return std::nullopt;
  // Every stored event is sent; a search that can store no more ends its watchers.
  if (auto halted = streams_.log_.Halted(search_id_)) return ToGrpc(*halted);
  if (batch.live) return std::nullopt;
  // Not running here (or not yet): it may be over without a FINISHED event (refused at start).
  auto now = storage::SearchRepository(streams_.db_).Get(search_id_);
  if (now.ok() && storage::IsFinal(now->state) && now->last_sequence <= last_) {
    return grpc::Status::OK;
  }
  return std::nullopt;
}

void WatchStream::Written(bool ok) {
  const EventLog::EventPtr sent = std::move(writing_);
  if (!ok) return End(grpc::Status(grpc::StatusCode::CANCELLED, "the watcher went away"));
  last_ = sent->sequence();
  if (sent->kind() == v1::SearchEvent::FINISHED) return End(grpc::Status::OK);
  PumpLocked();
}

void WatchStream::End(const grpc::Status& status) {
  if (ended_) return;
  ended_ = true;
  writer_.Finish(status, &finished_);
}

}  // namespace seekd::server
