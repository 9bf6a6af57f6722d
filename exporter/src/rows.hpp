#pragma once
// One stored search event as a row of the seekd_events table: the columns the fleet's queries
// use, and the whole event as JSON for everything else.

#include <cstdint>
#include <string>

#include "seekd/v1/search.pb.h"

namespace seekd::exporter {

struct EventRow {
  std::string search_id;
  std::int64_t sequence = 0;
  std::string kind;     // the SearchEvent.Kind's name, e.g. "DETECTION"
  std::string robot;    // the search's robot
  std::string map;      // the search's map id
  std::string targets;  // a JSON array of the search's targets
  std::string state;    // the search's state after a STATE_CHANGED or FINISHED event, else ""
  double elapsed_s = 0;
  std::string location;  // the location's name, "" when the event has none
  std::string message;
  std::string stored_at;  // RFC 3339, when seekd stored the event
  std::string event;      // the SearchEvent in proto3 JSON, field names as in the proto
};

EventRow ToRow(const v1::Search& search, const v1::SearchEvent& event);

}  // namespace seekd::exporter
