#pragma once
// A search event as the API has it and as seekd stores it (storage/event_payload.hpp): the
// stored form is seekd's own, and the API's event is made from it when it is read.

#include "seekd/core/status.hpp"
#include "seekd/storage/event_payload.hpp"
#include "seekd/v1/search.pb.h"

namespace seekd::server {

// The kind column's word for an event kind (STATE_CHANGED, ..., POSE).
std::string_view KindWord(v1::SearchEvent::Kind kind);

// The event's fields but its search id and sequence, which are the row's.
storage::EventPayload ToPayload(const v1::SearchEvent& event);
// DATA_LOSS for a kind this seekd does not know.
[[nodiscard]] Result<v1::SearchEvent> FromPayload(const storage::EventPayload& payload);

}  // namespace seekd::server
