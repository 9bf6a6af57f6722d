// ObjectService's answers from the memory of searches: WhereIs, and the learned values of
// GetPriors (docs/learning.md).
#include <google/protobuf/util/time_util.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "convert.hpp"
#include "seekd/server/learned.hpp"
#include "seekd/storage/memory_repository.hpp"
#include "seekd/storage/repositories.hpp"
#include "services.hpp"
#include "status_mapping.hpp"

namespace seekd::server {
namespace {

// The map asked for; else the map of the last sighting; else the only map.
Result<storage::MapRecord> MapToAsk(storage::Database& db, const std::string& object,
                                    const std::string& map) {
  storage::MapRepository maps(db);
  if (!map.empty()) return maps.Get(map);
  SEEKD_ASSIGN_OR_RETURN(auto last, storage::MemoryRepository(db).LastSighting(object, ""));
  if (last) return maps.Get((last)->map_id);
  storage::PageRequest two;
  two.limit = 2;
  SEEKD_ASSIGN_OR_RETURN(auto page, maps.List(two));
  if (page.items.size() == 1) return page.items[0];
  return Status::FailedPrecondition(
      page.items.empty() ? "there is no map yet; import one first"
                         : "'" + object + "' was never seen; name the map to ask about (map)");
}

void ToProto(const storage::Sighting& s, double now_s, v1::Sighting* out) {
  out->set_map_id(s.map_id);
  out->set_location_name(s.location_name);
  out->mutable_position()->set_x(s.x);
  out->mutable_position()->set_y(s.y);
  *out->mutable_time() = google::protobuf::util::TimeUtil::NanosecondsToTimestamp(
      static_cast<std::int64_t>(std::llround(s.seen_at_s * 1e9)));
  out->set_age_s(std::max(0.0, now_s - s.seen_at_s));
  out->set_search_id(s.search_id);
  out->set_confidence(s.confidence);
  out->set_photo_id(s.photo_id);
}

Status WhereIs(storage::Database& db, double now_s, const v1::WhereIsRequest& request,
               v1::WhereIsResponse* response) {
  LearningInput input;
  input.options = FromProto(request.learning());
  input.now_s = now_s;
  SEEKD_RETURN_IF_ERROR(input.options.Validate().WithPrefix("learning"));
  auto read = db.Read();  // one snapshot for the whole answer
  SEEKD_ASSIGN_OR_RETURN(auto object, storage::ObjectRepository(db).Get(request.object()));
  SEEKD_ASSIGN_OR_RETURN(auto map, MapToAsk(db, object.name, request.map()));
  SEEKD_ASSIGN_OR_RETURN(auto last,
                         storage::MemoryRepository(db).LastSighting(object.name, map.id));
  SEEKD_ASSIGN_OR_RETURN(auto locations, storage::LocationRepository(db).ListAll(map.id));
  SEEKD_ASSIGN_OR_RETURN(auto learned, LearnedBeliefs(db, object.name, map.id, locations, input));
  std::stable_sort(learned.locations.begin(), learned.locations.end(),
                   [](const auto& a, const auto& b) { return a.learned > b.learned; });
  response->set_object(object.name);
  response->set_map_id(map.id);
  if (last) ToProto(*last, now_s, response->mutable_last_seen());
  for (const auto& b : learned.locations) {
    auto* out = response->add_locations();
    out->set_location_id(b.location_id);
    out->set_location_name(b.location_name);
    out->set_annotated(b.annotated);
    out->set_learned(b.learned);
    out->set_times_found(b.found);
    out->set_times_missed(b.missed);
  }
  response->set_searches(learned.searches);
  return Status::Ok();
}

}  // namespace

grpc::Status ObjectServiceImpl::WhereIs(grpc::ServerContext*, const v1::WhereIsRequest* request,
                                        v1::WhereIsResponse* response) {
  return ToGrpc(server::WhereIs(db_, calendar_.NowS(), *request, response));
}

// Each prior's object on its map: the annotated and learned probabilities, and the evidence.
Status ObjectServiceImpl::AddLearned(v1::GetPriorsResponse* response) {
  LearningInput input;
  input.now_s = calendar_.NowS();
  std::map<std::pair<std::string, std::string>, std::map<std::string, LocationBelief>> known;
  for (auto& prior : *response->mutable_priors()) {
    auto key = std::make_pair(prior.object(), prior.map_id());
    auto it = known.find(key);
    if (it == known.end()) {
      SEEKD_ASSIGN_OR_RETURN(auto locations,
                             storage::LocationRepository(db_).ListAll(prior.map_id()));
      SEEKD_ASSIGN_OR_RETURN(auto learned,
                             LearnedBeliefs(db_, prior.object(), prior.map_id(), locations, input));
      std::map<std::string, LocationBelief> by_id;
      for (auto& b : learned.locations) by_id[b.location_id] = b;
      it = known.emplace(key, std::move(by_id)).first;
    }
    const LocationBelief& b = it->second[prior.location_id()];
    prior.set_annotated_probability(b.annotated);
    prior.set_learned_probability(b.learned);
    prior.set_times_found(b.found);
    prior.set_times_missed(b.missed);
  }
  return Status::Ok();
}

}  // namespace seekd::server
