#pragma once
// A search event as the API has it and as seekd has it (core/search_event.hpp, stored as
// storage/event_payload.hpp says): the API's event is made from seekd's when it is read.

#include "seekd/core/status.hpp"
#include "seekd/storage/event_payload.hpp"
#include "seekd/v1/search.pb.h"

namespace seekd::server {

// The kind column's word for an event kind (STATE_CHANGED, ..., POSE).
std::string_view KindWord(v1::SearchEvent::Kind kind);

// The event's fields but its search id and sequence, which are the row's.
SearchEvent ToPayload(const v1::SearchEvent& event);
// The API's event; KIND_UNSPECIFIED for kUnknown.
v1::SearchEvent ToApi(const SearchEvent& event);
// The API's event from a stored one: DATA_LOSS for one that names no kind or a bad time.
[[nodiscard]] Result<v1::SearchEvent> FromPayload(const SearchEvent& payload);

}  // namespace seekd::server
