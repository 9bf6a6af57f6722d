#pragma once
// The home's memory of its objects: each accepted sighting of an object, and what
// each search found or did not find of each of its targets. Written with a search's events (in
// the same transaction, see PendingEvent::memory), read to say where an object was last seen
// and to learn its priors.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/storage/database.hpp"

namespace seekd::storage {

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

struct SearchOutcome {
  std::string search_id;
  std::string object;  // name
  std::string map_id;
  double ended_at_s = 0;                // Unix seconds
  std::optional<std::string> found_at;  // the location's name
  std::vector<std::string> searched;    // names of the locations searched
};

// What one stored event adds to the memory.
struct Memory {
  std::vector<Sighting> sightings;
  std::vector<SearchOutcome> outcomes;
  bool empty() const { return sightings.empty() && outcomes.empty(); }
};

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
