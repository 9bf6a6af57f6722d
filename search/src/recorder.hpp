#pragma once
// The run's events and state: each event made from the run's progress, told through the sink,
// and stored before the robot moves again. The first event that cannot be stored halts the
// search; its final state is retried until it is stored.

#include <atomic>
#include <string>
#include <string_view>

#include "run_state.hpp"
#include "seekd/search/event_sink.hpp"
#include "seekd/storage/records.hpp"

namespace seekd::search {

class Recorder {
 public:
  Recorder(RunState& run, EventSink& sink) : run_(run), sink_(sink) {}

  // An event of `kind` with the run's elapsed time, pose, counts and found targets.
  SearchEvent Event(EventKind kind) const;
  // The same, at `location`.
  SearchEvent At(EventKind kind, const storage::LocationRecord& location) const;

  // Posts the event; Recorded stores what is posted (its failure halts the search).
  void Tell(SearchEvent event) { sink_.Post(std::move(event)); }
  [[nodiscard]] Status Recorded();
  // Stores the event with a state change, and waits; a failure halts the search.
  [[nodiscard]] Status Record(SearchEvent event, StateChange change, std::string_view what);
  // STATE_CHANGED to `state`, stored with the search's row.
  void SetState(SearchState state, const std::string& message);
  // Stores the FINISHED event and final state, retrying until it is stored; false when the
  // server shuts down first (the next start records the search as INTERRUPTED).
  bool StoreFinal(const SearchEvent& finished, const StateChange& change,
                  const std::atomic<bool>& interrupted);

  // Why the search could not store its events; OK while it could.
  const Status& failure() const { return failure_; }

 private:
  void Stored(const Status& status, std::string_view what);

  RunState& run_;
  EventSink& sink_;
  Status failure_;
};

}  // namespace seekd::search
