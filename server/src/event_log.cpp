#include "seekd/server/event_log.hpp"

#include <google/protobuf/util/time_util.h>

#include <algorithm>
#include <thread>

#include "stored_event.hpp"

namespace seekd::server {

// A subscriber as the feeds hold it: cleared (under its mutex) when it unsubscribes, so a
// wake-up that raced with the unsubscription finds no one.
struct EventLog::Subscription {
  std::string search_id;
  std::mutex mutex;
  FeedSubscriber* subscriber;
};

namespace {

// The API's event from a stored row (the row's kind where an old payload left it out).
Result<v1::SearchEvent> StoredEvent(const storage::SearchEventRecord& row) {
  SEEKD_ASSIGN_OR_RETURN(auto payload, storage::DecodeEventPayload(row.payload_json));
  if (payload.kind == EventKind::kUnknown) {
    payload.kind = ParseEventKind(row.kind).value_or(EventKind::kUnknown);
  }
  return FromPayload(payload);
}

}  // namespace

std::string EventLog::StoredPayload(const std::string& search_id, v1::SearchEvent& event) {
  event.set_search_id(search_id);
  event.clear_sequence();
  // Not TimeUtil::GetCurrentTime(): in protobuf 3.21 it has whole seconds only.
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  *event.mutable_time() = google::protobuf::util::TimeUtil::NanosecondsToTimestamp(
      std::chrono::duration_cast<std::chrono::nanoseconds>(now).count());
  return storage::EncodeEventPayload(ToPayload(event));
}

EventLog::Feed& EventLog::FeedOf(const std::string& search_id) {
  auto [it, created] = feeds_.try_emplace(search_id);
  it->second.touched = ++clock_;
  if (created) DropIdleFeeds(search_id);
  return it->second;
}

void EventLog::DropIdleFeeds(const std::string& keep) {
  std::vector<std::pair<std::uint64_t, std::string>> idle;
  for (const auto& [id, feed] : feeds_) {
    if (feed.subscribers.empty() && !feed.live && id != keep) idle.emplace_back(feed.touched, id);
  }
  if (idle.size() <= kIdleFeeds) return;
  std::sort(idle.begin(), idle.end());
  for (std::size_t i = 0; i + kIdleFeeds < idle.size(); ++i) feeds_.erase(idle[i].second);
}

// The event is stored: keep it in the feed, then tell the feed's subscribers.
void EventLog::Publish(const std::string& search_id, std::int64_t seq, v1::SearchEvent event) {
  event.set_sequence(seq);
  if (listener_) listener_(search_id, event);
  if (stored_observer_) stored_observer_(search_id, event);
  const bool finished = event.kind() == v1::SearchEvent::FINISHED;
  auto stored = std::make_shared<const v1::SearchEvent>(std::move(event));
  std::vector<std::shared_ptr<Subscription>> subscribers;
  {
    std::scoped_lock lock(mutex_);
    Feed& feed = FeedOf(search_id);
    if (!feed.recent.empty() && feed.recent.back()->sequence() + 1 != seq) feed.recent.clear();
    feed.recent.push_back(stored);
    if (feed.recent.size() > kRecentEvents) feed.recent.pop_front();
    feed.live = !finished;
    subscribers = feed.subscribers;
  }
  changed_.notify_all();
  Tell(std::move(subscribers), stored);
}

namespace {

void TellEach(const std::vector<std::shared_ptr<EventLog::Subscription>>& subscribers,
              std::size_t begin, std::size_t end, const EventLog::EventPtr& event) {
  for (std::size_t i = begin; i < end; ++i) {
    auto& s = *subscribers[i];
    std::scoped_lock lock(s.mutex);
    if (s.subscriber != nullptr) s.subscriber->OnFeed(event);
  }
}

}  // namespace

// Each write is sent on the thread that starts it, so a large audience is told by two threads.
void EventLog::Tell(std::vector<std::shared_ptr<Subscription>> subscribers, const EventPtr& event) {
  constexpr std::size_t kAlone = 128;
  if (subscribers.size() <= kAlone) return TellEach(subscribers, 0, subscribers.size(), event);
  const std::size_t half = subscribers.size() / 2;
  std::jthread helper([&] { TellEach(subscribers, half, subscribers.size(), event); });
  TellEach(subscribers, 0, half, event);
}

storage::PendingEvent EventLog::Pending(const std::string& search_id, v1::SearchEvent& event) {
  storage::PendingEvent stored;
  stored.search_id = search_id;
  stored.kind = std::string(KindWord(event.kind()));
  stored.payload_json = StoredPayload(search_id, event);
  return stored;
}

Result<std::int64_t> EventLog::Append(const std::string& search_id, v1::SearchEvent event) {
  storage::PendingEvent stored = Pending(search_id, event);
  return Store(std::move(event), std::move(stored));
}

Result<std::int64_t> EventLog::AppendWithState(const std::string& search_id, v1::SearchEvent event,
                                               storage::SearchState state,
                                               const std::vector<std::string>& found,
                                               const std::string& message,
                                               const std::string& unsearched_json,
                                               storage::Memory memory) {
  storage::PendingEvent stored = Pending(search_id, event);
  stored.memory = std::move(memory);
  stored.state = state;
  stored.found = found;
  stored.message = message;
  stored.unsearched_json = unsearched_json;
  return Store(std::move(event), std::move(stored));
}

EventLog::~EventLog() = default;  // the committer (the last member) stores what is posted first

void EventLog::Post(const std::string& search_id, v1::SearchEvent event) {
  if (listener_) {  // the observer hears each event before its search goes on
    auto seq = Append(search_id, std::move(event));
    std::scoped_lock lock(commit_mutex_);
    if (!seq.ok() && posted_[search_id].failure.ok()) posted_[search_id].failure = seq.status();
    return;
  }
  auto waiting = std::make_unique<Waiting>();
  waiting->stored = Pending(search_id, event);
  waiting->event = std::move(event);
  waiting->posted = true;
  std::scoped_lock lock(commit_mutex_);
  if (!committer_.joinable()) {
    committer_ = std::jthread([this](std::stop_token stop) { CommitPosted(stop); });
  }
  ++posted_[search_id].queued;
  queue_.push_back(waiting.release());
  if (committing_) {
    arrived_.notify_one();
  } else {
    unclaimed_.notify_one();
  }
}

Status EventLog::Flush(const std::string& search_id) {
  std::unique_lock lock(commit_mutex_);
  if (posted_.find(search_id) == posted_.end()) return Status::Ok();
  if (!committing_ && !queue_.empty()) CommitQueued(lock);
  flushed_.wait(lock, [&] {
    auto it = posted_.find(search_id);
    return it == posted_.end() || it->second.queued == 0;
  });
  auto it = posted_.find(search_id);
  if (it == posted_.end()) return Status::Ok();
  Status failure = std::move(it->second.failure);
  posted_.erase(it);
  return failure;
}

// One commit runs at a time. An appender that finds none running leads one; the others wait,
// each woken once: when its event is committed, or to lead the commit after the current one.
Result<std::int64_t> EventLog::Store(v1::SearchEvent event, storage::PendingEvent stored) {
  Waiting waiting;
  waiting.stored = std::move(stored);
  waiting.event = std::move(event);
  std::unique_lock lock(commit_mutex_);
  queue_.push_back(&waiting);
  if (committing_) {
    arrived_.notify_one();
    waiting.wake.wait(lock, [&] { return waiting.done || waiting.lead; });
  }
  if (!waiting.done) CommitQueued(lock);
  return waiting.stored.sequence;
}

// Commits everything queued in one transaction, then publishes it in order: a search's events
// reach its feed in the order of their sequences.
void EventLog::CommitQueued(std::unique_lock<std::mutex>& lock) {
  committing_ = true;
  // Several searches are storing: give the others a moment (0.3 ms at most) to join, so that
  // the next commit carries as many as the last. One search alone never waits.
  if (last_batch_ > 1) {
    arrived_.wait_for(lock, std::chrono::microseconds(300),
                      [&] { return queue_.size() >= last_batch_; });
  }
  last_batch_ = queue_.size();
  std::vector<Waiting*> batch;
  batch.swap(queue_);
  lock.unlock();
  std::vector<storage::PendingEvent> events;
  events.reserve(batch.size());
  for (auto* w : batch) events.push_back(std::move(w->stored));
  storage::SearchRepository(db_).AppendBatch(events);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    batch[i]->stored = std::move(events[i]);
    const auto& seq = batch[i]->stored.sequence;
    if (seq.ok()) Publish(batch[i]->stored.search_id, *seq, std::move(batch[i]->event));
  }
  lock.lock();
  Committed(batch);
  HandOn();
}

// Wakes each appender of the batch (under the lock: a waiter returns, and its Waiting goes, only
// once it is released) and counts the posted events off.
void EventLog::Committed(const std::vector<Waiting*>& batch) {
  bool posted = false;
  for (auto* w : batch) {
    if (!w->posted) {
      w->done = true;
      w->wake.notify_one();
      continue;
    }
    Posted& p = posted_[w->stored.search_id];
    --p.queued;
    if (!w->stored.sequence.ok() && p.failure.ok()) p.failure = w->stored.sequence.status();
    delete w;
    posted = true;
  }
  if (posted) flushed_.notify_all();
}

// The next commit is led by the first appender still waiting, or else by the committer.
void EventLog::HandOn() {
  committing_ = false;
  for (auto* w : queue_) {
    if (w->posted) continue;
    committing_ = true;
    w->lead = true;
    w->wake.notify_one();
    return;
  }
  if (!queue_.empty()) unclaimed_.notify_one();
}

// Commits posted events that no appender is there to lead; at the end, what is left.
void EventLog::CommitPosted(std::stop_token stop) {
  std::unique_lock lock(commit_mutex_);
  for (;;) {
    unclaimed_.wait(lock, stop, [&] { return !committing_ && !queue_.empty(); });
    if (committing_ || queue_.empty()) return;  // asked to stop, with nothing left
    CommitQueued(lock);
  }
}

Result<std::vector<v1::SearchEvent>> EventLog::After(const std::string& search_id,
                                                     std::int64_t after, int limit) {
  SEEKD_ASSIGN_OR_RETURN(auto records,
                         storage::SearchRepository(db_).EventsAfter(search_id, after, limit));
  std::vector<v1::SearchEvent> out;
  for (const auto& r : records) {
    auto e = StoredEvent(r);
    if (!e.ok()) {
      return e.status().WithPrefix("event " + std::to_string(r.sequence) + " of " + search_id);
    }
    e->set_search_id(search_id);
    e->set_sequence(r.sequence);
    out.push_back(std::move(e).value());
  }
  return out;
}

Result<EventLog::Batch> EventLog::Next(const std::string& search_id, std::int64_t after,
                                       int limit) {
  Batch batch;
  {
    std::scoped_lock lock(mutex_);
    auto it = feeds_.find(search_id);
    if (it != feeds_.end()) {
      const Feed& feed = it->second;
      batch.live = feed.live;
      if (!feed.recent.empty() && feed.recent.front()->sequence() <= after + 1) {
        // The feed's sequences are consecutive (Publish keeps them so): index, do not scan.
        const auto first =
            std::min(feed.recent.size(),
                     static_cast<std::size_t>(after + 1 - feed.recent.front()->sequence()));
        const auto last = std::min(feed.recent.size(), first + static_cast<std::size_t>(limit));
        batch.events.assign(feed.recent.begin() + first, feed.recent.begin() + last);
        return batch;
      }
    }
  }
  // Older than the feed holds: a catch-up from SQLite.
  SEEKD_ASSIGN_OR_RETURN(auto stored, After(search_id, after, limit));
  for (auto& e : stored)
    batch.events.push_back(std::make_shared<const v1::SearchEvent>(std::move(e)));
  return batch;
}

std::shared_ptr<EventLog::Subscription> EventLog::MakeSubscription(const std::string& search_id,
                                                                   FeedSubscriber* subscriber) {
  auto s = std::make_shared<Subscription>();
  s->search_id = search_id;
  s->subscriber = subscriber;
  return s;
}

void EventLog::Subscribe(const std::shared_ptr<Subscription>& subscription) {
  std::scoped_lock lock(mutex_);
  FeedOf(subscription->search_id).subscribers.push_back(subscription);
}

void EventLog::Unsubscribe(const std::shared_ptr<Subscription>& subscription) {
  {
    std::scoped_lock lock(subscription->mutex);
    subscription->subscriber = nullptr;
  }
  std::scoped_lock lock(mutex_);
  auto it = feeds_.find(subscription->search_id);
  if (it == feeds_.end()) return;
  auto& subs = it->second.subscribers;
  subs.erase(std::remove(subs.begin(), subs.end(), subscription), subs.end());
}

std::size_t EventLog::Watchers() {
  std::scoped_lock lock(mutex_);
  std::size_t n = 0;
  for (const auto& [id, feed] : feeds_) n += feed.subscribers.size();
  return n;
}

void EventLog::WakeAll() {
  std::vector<std::shared_ptr<Subscription>> subscribers;
  {
    std::scoped_lock lock(mutex_);
    for (const auto& [id, feed] : feeds_) {
      subscribers.insert(subscribers.end(), feed.subscribers.begin(), feed.subscribers.end());
    }
  }
  changed_.notify_all();
  Tell(std::move(subscribers));
}

void EventLog::WaitForNewer(const std::string& search_id, std::int64_t after,
                            std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] {
    auto it = feeds_.find(search_id);
    const bool newer = it != feeds_.end() && !it->second.recent.empty() &&
                       it->second.recent.back()->sequence() > after;
    return newer || halted_.count(search_id) > 0;
  });
}

void EventLog::Halt(const std::string& search_id, Status why) {
  std::vector<std::shared_ptr<Subscription>> subscribers;
  {
    std::scoped_lock lock(mutex_);
    halted_.emplace(search_id, std::move(why));
    Feed& feed = FeedOf(search_id);
    feed.live = false;
    subscribers = feed.subscribers;
  }
  changed_.notify_all();
  Tell(std::move(subscribers));
}

void EventLog::ClearHalt(const std::string& search_id) {
  std::scoped_lock lock(mutex_);
  halted_.erase(search_id);
}

std::optional<Status> EventLog::Halted(const std::string& search_id) {
  std::scoped_lock lock(mutex_);
  auto it = halted_.find(search_id);
  if (it == halted_.end()) return std::nullopt;
  return it->second;
}

}  // namespace seekd::server
