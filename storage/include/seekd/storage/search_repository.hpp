#pragma once
// Searches and their numbered event logs. Events are appended in their own transaction before
// anyone is told of them, so what a watcher saw is always on disk.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "seekd/storage/database.hpp"
#include "seekd/storage/memory_repository.hpp"
#include "seekd/storage/records.hpp"

namespace seekd::storage {

using seekd::IsFinal;
using seekd::ParseSearchState;
using seekd::SearchState;
using seekd::ToString;

struct SearchRecord {
  std::string id;  // "search-N"
  std::string map_id;
  std::string robot_id;
  std::vector<std::string> targets;
  std::string strategy;
  std::string cost_function;
  std::string request_json;
  SearchState state = SearchState::kPending;
  std::vector<std::string> found;
  std::string message;
  std::string created_at;
  std::string finished_at;
  std::int64_t last_sequence = 0;
  std::string unsearched_json = "[]";  // [{location_id, location_name, reason, attempts}]
  std::string started_by;              // the token's name; empty for an anonymous caller
  std::string cancelled_by;            // the same, for the first CancelSearch
};

struct NewSearch {
  std::string map_id;
  std::string robot_id;
  std::vector<std::string> targets;
  std::string strategy;
  std::string cost_function;
  std::string request_json;
  std::string started_by;  // the caller's token name ("" when anonymous)
};

// One entry of a search's log. `payload_json` carries the kind's fields.
struct SearchEventRecord {
  std::int64_t sequence = 0;
  std::string kind;
  std::string payload_json;
  std::string created_at;
};

// One event of a group commit, with the state change it announces when `state` is set.
struct PendingEvent {
  std::string search_id;
  std::string kind;
  std::string payload_json;
  std::optional<SearchState> state;
  std::vector<std::string> found;
  std::string message;
  std::string unsearched_json = "[]";
  Memory memory;  // stored with the event
  Result<std::int64_t> sequence = Status::Internal("not stored yet");  // set by AppendBatch
};

class SearchRepository {
 public:
  explicit SearchRepository(Database& db) : db_(db) {}
  // NOT_FOUND for an unknown map.
  [[nodiscard]] Result<SearchRecord> Create(const NewSearch& search);
  [[nodiscard]] Result<SearchRecord> Get(std::string_view id);
  // Records who asked for the cancel (the first caller only). NOT_FOUND for an unknown search.
  [[nodiscard]] Status SetCancelledBy(std::string_view id, std::string_view caller);
  // Newest first; `state` filters when set.
  [[nodiscard]] Result<Page<SearchRecord>> List(std::optional<SearchState> state,
                                                const PageRequest& page);
  // Sets the state (and, for a final state, finished_at), the objects found and a message.
  [[nodiscard]] Status Update(std::string_view id, SearchState state,
                              const std::vector<std::string>& found, const std::string& message);
  // The same, and appends the event that announces it, in one transaction (a reader never sees
  // the new state without its event). Returns the event's sequence number.
  // `unsearched_json` replaces the row's list of locations not searched.
  [[nodiscard]] Result<std::int64_t> UpdateWithEvent(std::string_view id, SearchState state,
                                                     const std::vector<std::string>& found,
                                                     const std::string& message,
                                                     const std::string& kind,
                                                     const std::string& payload_json,
                                                     const std::string& unsearched_json = "[]");
  // Appends the next event; returns its sequence number.
  [[nodiscard]] Result<std::int64_t> AppendEvent(std::string_view id, const std::string& kind,
                                                 const std::string& payload_json);
  // Stores the events, in order, in one transaction (each in its own savepoint, so that one
  // that fails, e.g. for a search deleted meanwhile, fails alone), and sets each one's
  // sequence or failure. When the commit fails, every event fails with its status.
  void AppendBatch(std::vector<PendingEvent>& events);
  // Events with sequence > after, in order, at most `limit`.
  [[nodiscard]] Result<std::vector<SearchEventRecord>> EventsAfter(std::string_view id,
                                                                   std::int64_t after, int limit);
  // Marks every search left PENDING, PLANNING or RUNNING as INTERRUPTED, with an event each;
  // returns their ids. For start-up after a stop or a crash.
  [[nodiscard]] Result<std::vector<std::string>> InterruptUnfinished();
  // Searches that refer to the map.
  [[nodiscard]] Result<int> CountForMap(std::string_view map_id);

 private:
  Database& db_;
};

}  // namespace seekd::storage
