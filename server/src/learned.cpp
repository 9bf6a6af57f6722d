#include "seekd/server/learned.hpp"

#include <algorithm>
#include <map>

#include "seekd/maps/geojson.hpp"
#include "seekd/storage/memory_repository.hpp"

namespace seekd::server {
namespace {

std::vector<double> Annotated(const std::string& object,
                              const std::vector<storage::LocationRecord>& locations,
                              const planner::ProbabilityTable& table) {
  std::vector<PriorCategory> column;
  // No prior for the object on a location: it is not ruled out, so it counts as unlikely; on one
  // whose levels have priors of their own, the most likely level's.
  for (const auto& location : locations) column.push_back(maps::PriorOn(location.spec, object));
  return planner::LocationProbabilities(column, table);
}

// The outcomes as the learning reads them: locations by index (names no longer on the map are
// left out), and the counts per location.
std::vector<planner::SearchEvidence> Evidence(const std::vector<storage::SearchOutcome>& outcomes,
                                              std::vector<LocationBelief>& beliefs) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < beliefs.size(); ++i) index[beliefs[i].location_name] = i;
  std::vector<planner::SearchEvidence> past;
  for (const auto& o : outcomes) {
    planner::SearchEvidence e;
    e.time_s = o.ended_at_s;
    if (o.found_at) {
      const auto it = index.find(*o.found_at);
      if (it == index.end()) continue;
      e.found_at = it->second;
      ++beliefs[it->second].found;
    }
    for (const auto& name : o.searched) {
      const auto it = index.find(name);
      if (it == index.end() || (e.found_at && *e.found_at == it->second)) continue;
      e.searched.push_back(it->second);
      ++beliefs[it->second].missed;
    }
    past.push_back(std::move(e));
  }
  return past;
}

}  // namespace

Result<LearnedMap> LearnedBeliefs(storage::Database& db, const std::string& object,
                                  const std::string& map_id,
                                  const std::vector<storage::LocationRecord>& locations,
                                  const LearningInput& input) {
  SEEKD_ASSIGN_OR_RETURN(auto outcomes, storage::MemoryRepository(db).Outcomes(object, map_id));
  std::vector<LocationBelief> beliefs(locations.size());
  const std::vector<double> annotated = Annotated(object, locations, input.table);
  for (std::size_t i = 0; i < locations.size(); ++i) {
    beliefs[i].location_id = locations[i].id;
    beliefs[i].location_name = locations[i].spec.name;
    beliefs[i].annotated = beliefs[i].learned = annotated[i];
  }
  const auto past = Evidence(outcomes, beliefs);
  if (!past.empty()) {  // else nothing learned: the annotated values exactly
    const planner::LearnedPrior learned =
        planner::Learn(annotated, past, input.detector, input.options, input.now_s);
    for (std::size_t i = 0; i < beliefs.size(); ++i) beliefs[i].learned = learned.probabilities[i];
  }
  return LearnedMap{std::move(beliefs), static_cast<int>(past.size())};
}

}  // namespace seekd::server
