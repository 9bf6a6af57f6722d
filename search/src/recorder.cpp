#include "recorder.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

namespace seekd::search {

SearchEvent Recorder::Event(EventKind kind) const {
  SearchEvent e;
  e.kind = kind;
  e.elapsed_s = run_.robot.clock->NowS() - run_.t0;
  e.robot_pose = run_.pose;
  e.locations_done = run_.done;
  e.locations_total = run_.total;
  e.found.assign(run_.found.begin(), run_.found.end());
  // A search on several robots: its state changes and its end are the search's own.
  const bool own =
      run_.request.team && (kind == EventKind::kStateChanged || kind == EventKind::kFinished);
  if (!own) e.robot = run_.robot.id;
  return e;
}

SearchEvent Recorder::At(EventKind kind, const storage::LocationRecord& location) const {
  SearchEvent e = Event(kind);
  e.location_id = location.id;
  e.location_name = location.spec.name;
  return e;
}

// No motion that is not recorded: the first event that cannot be stored halts the search.
void Recorder::Stored(const Status& status, std::string_view what) {
  if (status.ok() || !failure_.ok()) return;
  const std::string& id = run_.id;
  SPDLOG_ERROR("search {}: cannot store {}; stopping the search: {}", id, what, status.message());
  failure_ = status;
  // Only a full disk clears by itself; anything else is a fault to report as what it is.
  const bool full = status.code() == StatusCode::kResourceExhausted;
  sink_.Halt(full ? Status::Unavailable("search " + id + " stopped: its events cannot be stored (" +
                                        status.message() +
                                        "); its final state is stored once there is space")
                  : Status::Internal("search " + id + " stopped: " + std::string(what) +
                                     " could not be stored (" + status.message() +
                                     "); the server log has the details"));
  run_.halt.request_stop();
}

Status Recorder::Recorded() {
  const Status flushed = sink_.Flush();
  Stored(flushed, "an event");
  return flushed;
}

Status Recorder::Record(SearchEvent event, StateChange change, std::string_view what) {
  const Status stored = sink_.Record(std::move(event), std::move(change));
  Stored(stored, what);
  return stored;
}

void Recorder::SetState(SearchState state, const std::string& message) {
  SearchEvent e = Event(EventKind::kStateChanged);
  e.state = state;
  e.message = message;
  (void)Record(std::move(e), {state, {run_.found.begin(), run_.found.end()}, message, {}},
               "a state change");
}

bool Recorder::StoreFinal(const SearchEvent& finished, const StateChange& change,
                          const std::atomic<bool>& interrupted) {
  for (int attempt = 0;; ++attempt) {
    const Status stored = sink_.Record(finished, change);
    if (stored.ok()) break;
    if (attempt == 0) {
      SPDLOG_ERROR("search {}: cannot store its final state {}; retrying: {}", run_.id,
                   ToString(change.state), stored.message());
    }
    if (interrupted) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  sink_.ClearHalt();
  return true;
}

}  // namespace seekd::search
