#pragma once
// The home's memory of its objects: each accepted sighting of an object, and what
// each search found or did not find of each of its targets. Written with a search's events (in
// the same transaction, see PendingEvent::memory), read to say where an object was last seen
// and to learn its priors.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/search_event.hpp"
#include "seekd/storage/database.hpp"

namespace seekd::storage {

// The memory's types are the search's own (core/search_event.hpp).
using seekd::Memory;
using seekd::SearchOutcome;
using seekd::Sighting;

class MemoryRepository {
 public:
  explicit MemoryRepository(Database& db) : db_(db) {}
  // The latest sighting of the object on the map (any map when `map` is empty); nullopt when it
  // was never seen there. NOT_FOUND for an unknown object or map.
  [[nodiscard]] Result<std::optional<Sighting>> LastSighting(std::string_view object,
                                                             std::string_view map);
  // The outcomes of the searches for the object on the map, oldest first. NOT_FOUND for an
  // unknown object or map.
  [[nodiscard]] Result<std::vector<SearchOutcome>> Outcomes(std::string_view object,
                                                            std::string_view map);

 private:
  Database& db_;
};

}  // namespace seekd::storage
