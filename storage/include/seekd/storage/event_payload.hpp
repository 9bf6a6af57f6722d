#pragma once
// A search event (core/search_event.hpp) in its stored form: the payload column holds JSON
// {"v": 1, ...} with the event's fields as snake_case keys (zero, empty and false values left
// out). The API's event is made from it when it is read, so renaming a field of the API changes
// no stored row; a change of this form is a new version, and a migration that converts the rows.

#include <string>
#include <string_view>

#include "seekd/core/search_event.hpp"
#include "seekd/core/status.hpp"

namespace seekd::storage {

inline constexpr int kEventPayloadVersion = 1;

std::string EncodeEventPayload(const SearchEvent& event);
// DATA_LOSS, naming what is wrong, when `json` is not a payload of a version this seekd knows.
[[nodiscard]] Result<SearchEvent> DecodeEventPayload(std::string_view json);

}  // namespace seekd::storage
