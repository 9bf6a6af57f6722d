#pragma once
// Where a search's events go. The engine tells each event through its sink and flushes before
// every motion, so no motion is commanded that is not recorded; a sink stores an event before
// anyone hears of it (the server's is its event log).

#include <string>
#include <vector>

#include "seekd/core/search_event.hpp"
#include "seekd/core/status.hpp"

namespace seekd::search {

// A change of the search's state, stored with the event that announces it.
struct StateChange {
  SearchState state = SearchState::kRunning;
  std::vector<std::string> found;  // the targets found so far
  std::string message;
  Memory memory;  // what the event adds to the memory of objects
};

class EventSink {
 public:
  virtual ~EventSink() = default;
  // Queues the event and returns at once.
  virtual void Post(SearchEvent event) = 0;
  // Waits until every event posted is stored: the first failure since the last Flush, or OK.
  [[nodiscard]] virtual Status Flush() = 0;
  // Stores the event and the state change together (the event's unsearched list is the
  // search's), and waits for it.
  [[nodiscard]] virtual Status Record(SearchEvent event, StateChange change) = 0;
  // The search stopped because its events cannot be stored: those who watch it hear `why`
  // once they have every stored event. Cleared when its final state is stored at last.
  virtual void Halt(Status why) = 0;
  virtual void ClearHalt() = 0;
};

}  // namespace seekd::search
