#pragma once
// What a search tells, in seekd's own words: its states, its events and what it adds to the
// memory of objects. The search engine makes these, the event log stores them as they are
// (storage/event_payload.hpp) and the API's messages are made from them when they are read, so
// renaming a field of the API changes neither the engine nor a stored row.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "seekd/core/pair_table.hpp"
#include "seekd/core/pose.hpp"

namespace seekd {

enum class SearchState {
  kPending,
  kPlanning,
  kRunning,
  kSucceeded,
  kExhausted,
  kCancelled,
  kFailed,
  kInterrupted,
  kIncomplete  // not every target found, and locations left unsearched (see `unsearched`)
};

inline constexpr std::array<std::pair<SearchState, std::string_view>, 9> kSearchStateWords = {{
    {SearchState::kPending, "PENDING"},
    {SearchState::kPlanning, "PLANNING"},
    {SearchState::kRunning, "RUNNING"},
    {SearchState::kSucceeded, "SUCCEEDED"},
    {SearchState::kExhausted, "EXHAUSTED"},
    {SearchState::kCancelled, "CANCELLED"},
    {SearchState::kFailed, "FAILED"},
    {SearchState::kInterrupted, "INTERRUPTED"},
    {SearchState::kIncomplete, "INCOMPLETE"},
}};

constexpr std::string_view ToString(SearchState s) {
  return SecondOf(kSearchStateWords, s).value_or("FAILED");
}

constexpr std::optional<SearchState> ParseSearchState(std::string_view word) {
  return FirstOf(kSearchStateWords, word);
}

constexpr bool IsFinal(SearchState s) {
  return s != SearchState::kPending && s != SearchState::kPlanning && s != SearchState::kRunning;
}

enum class EventKind {
  kUnknown,  // a stored row too old to name its kind in its payload
  kStateChanged,
  kPlanMade,
  kNavigating,
  kArrived,
  kViewpointSkipped,
  kLooked,
  kDetection,
  kLocationDone,
  kReplanned,
  kFinished,
  kNote,
  kRecovery,
  kPose,
};

// The stored words, spelled out: a renamed enumerator keeps its word.
inline constexpr std::array<std::pair<EventKind, std::string_view>, 13> kEventKindWords = {{
    {EventKind::kStateChanged, "STATE_CHANGED"},
    {EventKind::kPlanMade, "PLAN_MADE"},
    {EventKind::kNavigating, "NAVIGATING"},
    {EventKind::kArrived, "ARRIVED"},
    {EventKind::kViewpointSkipped, "VIEWPOINT_SKIPPED"},
    {EventKind::kLooked, "LOOKED"},
    {EventKind::kDetection, "DETECTION"},
    {EventKind::kLocationDone, "LOCATION_DONE"},
    {EventKind::kReplanned, "REPLANNED"},
    {EventKind::kFinished, "FINISHED"},
    {EventKind::kNote, "NOTE"},
    {EventKind::kRecovery, "RECOVERY"},
    {EventKind::kPose, "POSE"},
}};

// "" for kUnknown.
constexpr std::string_view ToString(EventKind k) {
  return SecondOf(kEventKindWords, k).value_or("");
}

constexpr std::optional<EventKind> ParseEventKind(std::string_view word) {
  return FirstOf(kEventKindWords, word);
}

struct EventBox {
  double x = 0, y = 0, width = 0, height = 0;  // px from the frame's top-left corner
  bool operator==(const EventBox&) const = default;
};

struct EventDetection {
  std::string object;
  double confidence = 0;
  std::optional<Eigen::Vector2d> position;  // map frame, m
  bool accepted = false;
  std::string photo_id, reason, category;
  std::optional<EventBox> box;
  std::string level{};  // the level of the location it was seen on, as a person says it
  bool operator==(const EventDetection&) const = default;
};

struct EventUnsearched {
  std::string location_id, location_name, reason;
  int attempts = 0;
  bool operator==(const EventUnsearched&) const = default;
};

// One event of a search; the search's id and the event's sequence are the log's.
struct SearchEvent {
  EventKind kind = EventKind::kUnknown;
  double elapsed_s = 0;
  std::optional<Pose2D> robot_pose;
  std::string location_id, location_name;
  std::vector<EventDetection> detections;
  std::string message;
  std::optional<SearchState> state;
  int locations_done = 0, locations_total = 0;
  std::vector<std::string> found, order;
  std::string time;  // RFC 3339, UTC; set when it is stored
  std::vector<EventUnsearched> unsearched;
  double recovery_s = 0;
  std::string robot;  // the robot whose doing it tells ("" for a team's own events)
  bool operator==(const SearchEvent&) const = default;
};

// An accepted sighting of an object.
struct Sighting {
  std::string object;  // name
  std::string map_id;
  std::string location_name;
  double x = 0, y = 0;   // map position, m
  double seen_at_s = 0;  // Unix seconds
  std::string search_id;
  double confidence = 0;
  std::string photo_id;  // "" when the detection kept no photo
};

// What a search found, or did not, of one of its targets.
struct SearchOutcome {
  std::string search_id;
  std::string object;  // name
  std::string map_id;
  double ended_at_s = 0;                // Unix seconds
  std::optional<std::string> found_at;  // the location's name
  std::vector<std::string> searched;    // names of the locations searched
};

// What one stored event adds to the memory of objects.
struct Memory {
  std::vector<Sighting> sightings;
  std::vector<SearchOutcome> outcomes;
  bool empty() const { return sightings.empty() && outcomes.empty(); }
};

}  // namespace seekd
