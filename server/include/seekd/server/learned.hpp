#pragma once
// An object's probabilities per location on one map: from its annotated categories, and learned
// from the memory of searches (planner/learning.hpp), with the evidence behind them. Shared by
// the expected-time planner, GetPriors and WhereIs.

#include <string>
#include <vector>

#include "seekd/planner/belief.hpp"
#include "seekd/planner/learning.hpp"
#include "seekd/storage/database.hpp"
#include "seekd/storage/records.hpp"

namespace seekd::server {

struct LearningInput {
  planner::ProbabilityTable table;
  planner::DetectorModel detector;
  planner::LearningOptions options;
  double now_s = 0;  // Unix seconds: how old the memory is
};

struct LocationBelief {
  std::string location_id;
  std::string location_name;
  double annotated = 0;  // P(at the location) from the categories
  double learned = 0;    // the same after the memory of searches
  int found = 0;         // searches that found the object there
  int missed = 0;        // searches that looked there in vain
};

struct LearnedMap {
  std::vector<LocationBelief> locations;  // in the order given
  int searches = 0;                       // past searches read
};

// NOT_FOUND for an unknown object.
[[nodiscard]] Result<LearnedMap> LearnedBeliefs(
    storage::Database& db, const std::string& object, const std::string& map_id,
    const std::vector<storage::LocationRecord>& locations, const LearningInput& input);

}  // namespace seekd::server
