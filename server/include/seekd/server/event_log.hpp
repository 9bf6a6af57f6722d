#pragma once
// The append-only event logs of all searches. Events are group-committed: those that arrive
// while a commit runs share the next transaction. An event is stored in SQLite first; only then is
// it kept in its search's feed (the recent events, in memory) and announced to the feed's
// subscribers, so a watcher never hears of an event a crash could lose. Watchers read from the
// feed and go to SQLite only for older events (a catch-up).
//
// An event is appended (its thread waits for the commit) or posted (it is queued, a committer
// thread stores it, and Flush waits for the search's posted events): a search posts what it
// tells and flushes before each motion, so no motion is commanded that is not recorded.

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "seekd/storage/search_repository.hpp"
#include "seekd/v1/search.pb.h"

namespace seekd::server {

// Told when a search's feed has news: a stored event (given, so that a subscriber that has all
// before it need not look it up), a halt, or a wake-up for all (a token was revoked; `event` is
// null for these). Called on the thread that made the news, without the log's locks; it must
// not block for long.
class FeedSubscriber {
 public:
  virtual ~FeedSubscriber() = default;
  virtual void OnFeed(const std::shared_ptr<const v1::SearchEvent>& event) = 0;
};

class EventLog {
 public:
  using EventPtr = std::shared_ptr<const v1::SearchEvent>;
  struct Subscription;

  explicit EventLog(storage::Database& db) : db_(db) {}
  ~EventLog();  // stores what is still posted
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;

  // Stores the event (its sequence is assigned here) and tells the watchers.
  [[nodiscard]] Result<std::int64_t> Append(const std::string& search_id, v1::SearchEvent event);
  // Stores a state change and the event announcing it in one transaction (with what it adds to
  // the memory of objects), then tells watchers.
  [[nodiscard]] Result<std::int64_t> AppendWithState(
      const std::string& search_id, v1::SearchEvent event, storage::SearchState state,
      const std::vector<std::string>& found, const std::string& message,
      const std::string& unsearched_json = "[]", storage::Memory memory = {});
  // Queues the event for the next commit and returns at once. With a listener set, appends it.
  void Post(const std::string& search_id, v1::SearchEvent event);
  // Waits until every event posted for the search is stored; the first failure among those
  // posted since the last Flush, or OK.
  [[nodiscard]] Status Flush(const std::string& search_id);

  // Stored events after `after`, at most `limit`, from SQLite.
  [[nodiscard]] Result<std::vector<v1::SearchEvent>> After(const std::string& search_id,
                                                           std::int64_t after, int limit);

  // Stored events after `after`, at most `limit`: from the feed when it holds the next one,
  // else from SQLite. `live`: this process is storing the search's events and the last was not
  // FINISHED (so an empty answer means "wait", not "maybe over").
  struct Batch {
    std::vector<EventPtr> events;
    bool live = false;
  };
  [[nodiscard]] Result<Batch> Next(const std::string& search_id, std::int64_t after, int limit);

  // A subscription for `subscriber`, not yet subscribed.
  static std::shared_ptr<Subscription> MakeSubscription(const std::string& search_id,
                                                        FeedSubscriber* subscriber);
  // The subscriber hears of the search's news from Subscribe until Unsubscribe returns; Poke
  // tells it once, as news would (so that its first look is serialised with Unsubscribe too).
  void Subscribe(const std::shared_ptr<Subscription>& subscription);
  void Poke(const std::shared_ptr<Subscription>& subscription) { Tell({subscription}); }
  void Unsubscribe(const std::shared_ptr<Subscription>& subscription);
  // Tells every subscriber of every search to look again (after a token is revoked).
  void WakeAll();

  // Waits until an event after `after` may exist for the search, or the timeout passes (or
  // the search is halted). For in-process followers; watchers subscribe instead.
  void WaitForNewer(const std::string& search_id, std::int64_t after,
                    std::chrono::milliseconds timeout);

  // A search whose events can no longer be stored (a full disk): it is stopped, and its
  // watchers end with `why` once they have every stored event. Cleared when the search's
  // final state is finally stored.
  void Halt(const std::string& search_id, Status why);
  void ClearHalt(const std::string& search_id);
  std::optional<Status> Halted(const std::string& search_id);

  // An in-process observer (seekd-lab) hears each event once it is stored (on the thread that
  // committed it), before the thread that appended it goes on. Set it before any search starts; it
  // must not append events itself.
  using Listener = std::function<void(const std::string& search_id, const v1::SearchEvent& event)>;
  void SetListener(Listener listener) { listener_ = std::move(listener); }
  // Told of each event once it is stored (on the thread that committed it), as the listener but
  // without changing how posted events are stored: for the metrics. Set it before any search
  // starts; it must be quick and must not append events.
  void SetStoredObserver(Listener observer) { stored_observer_ = std::move(observer); }
  // Open subscriptions to searches' feeds: the watchers.
  std::size_t Watchers();

  // Recent events kept in memory per search, and searches kept without subscribers.
  static constexpr std::size_t kRecentEvents = 1024;
  static constexpr std::size_t kIdleFeeds = 64;

 private:
  struct Feed {
    std::deque<EventPtr> recent;  // consecutive sequences
    bool live = false;
    std::vector<std::shared_ptr<Subscription>> subscribers;
    std::uint64_t touched = 0;  // for dropping the least recently used idle feed
  };
  struct Waiting {  // an event queued for the next commit: on its appender's stack, or posted
    storage::PendingEvent stored;
    v1::SearchEvent event;
    bool posted = false;           // owned by the queue: no one waits for it
    bool done = false;             // committed (or failed)
    bool lead = false;             // told to lead the next commit
    std::condition_variable wake;  // used under commit_mutex_ only
  };
  struct Posted {  // a search's posted events not yet committed
    std::size_t queued = 0;
    Status failure;
  };
  // The event stamped with its search and the time now, in its stored form
  // (storage/event_payload.hpp).
  std::string StoredPayload(const std::string& search_id, v1::SearchEvent& event);
  // The event as stored: its search, kind and payload.
  storage::PendingEvent Pending(const std::string& search_id, v1::SearchEvent& event);
  // Queues the event and waits for its commit, leading the commit when none is running.
  Result<std::int64_t> Store(v1::SearchEvent event, storage::PendingEvent stored);
  void CommitQueued(std::unique_lock<std::mutex>& lock);  // holding commit_mutex_
  void Committed(const std::vector<Waiting*>& batch);     // holding commit_mutex_
  void HandOn();                                          // holding commit_mutex_
  void CommitPosted(std::stop_token stop);                // the committer thread
  void Publish(const std::string& search_id, std::int64_t seq, v1::SearchEvent event);
  void Tell(std::vector<std::shared_ptr<Subscription>> subscribers, const EventPtr& event = {});
  Feed& FeedOf(const std::string& search_id);   // holding mutex_
  void DropIdleFeeds(const std::string& keep);  // holding mutex_; never drops `keep`

  storage::Database& db_;
  std::mutex commit_mutex_;
  std::condition_variable arrived_;
  std::vector<Waiting*> queue_;
  bool committing_ = false;
  std::size_t last_batch_ = 0;
  std::map<std::string, Posted> posted_;
  std::condition_variable flushed_;        // a posted event committed
  std::condition_variable_any unclaimed_;  // queued events with no commit running
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, Feed> feeds_;
  std::uint64_t clock_ = 0;
  std::map<std::string, Status> halted_;
  Listener listener_;
  Listener stored_observer_;
  std::jthread committer_;  // started by the first Post; last, so that it ends first
};

}  // namespace seekd::server
