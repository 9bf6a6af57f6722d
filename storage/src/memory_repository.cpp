#include "seekd/storage/memory_repository.hpp"

#include <nlohmann/json.hpp>

#include "internal.hpp"
#include "seekd/core/names.hpp"

namespace seekd::storage {
namespace {

using internal::ResolveMap;
using internal::ResolveObject;

// The rows of what a memory entry names: its object, map and search.
struct Named {
  std::int64_t object = 0, map = 0, search = 0;
};

Result<Named> Resolve(Database& db, const std::string& object, const std::string& map,
                      const std::string& search) {
  SEEKD_ASSIGN_OR_RETURN(auto o, ResolveObject(db, object));
  SEEKD_ASSIGN_OR_RETURN(auto m, ResolveMap(db, map));
  const auto s = ParseId("search", search);
  if (!s) return Status::InvalidArgument("no search " + Quoted(search));
  return Named{o, m, *s};
}

// An object or map deleted while its search ran is not remembered: the event is stored anyway.
Status Unremembered(const Status& why) {
  return why.code() == StatusCode::kNotFound ? Status::Ok() : why;
}

Status RecordSighting(Database& db, const Sighting& s) {
  auto rows = Resolve(db, s.object, s.map_id, s.search_id);
  if (!rows.ok()) return Unremembered(rows.status());
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db.Prepare(
          "INSERT INTO sightings(object_id, map_id, location_name, x, y, seen_at, search_id, "
          "confidence, photo_id) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)"));
  st.Bind(1, rows->object).Bind(2, rows->map).Bind(3, s.location_name).Bind(4, s.x);
  st.Bind(5, s.y).Bind(6, s.seen_at_s).Bind(7, rows->search).Bind(8, s.confidence);
  st.Bind(9, s.photo_id);
  return st.Run();
}

Status RecordOutcome(Database& db, const SearchOutcome& o) {
  auto rows = Resolve(db, o.object, o.map_id, o.search_id);
  if (!rows.ok()) return Unremembered(rows.status());
  SEEKD_ASSIGN_OR_RETURN(auto st, db.Prepare("INSERT OR REPLACE INTO search_outcomes(search_id, "
                                             "object_id, map_id, ended_at, found_at, "
                                             "searched) VALUES (?, ?, ?, ?, ?, ?)"));
  st.Bind(1, rows->search).Bind(2, rows->object).Bind(3, rows->map).Bind(4, o.ended_at_s);
  if (o.found_at) {
    st.Bind(5, *o.found_at);
  } else {
    st.BindNull(5);
  }
  st.Bind(6, nlohmann::json(o.searched).dump());
  return st.Run();
}

// The object's and the map's rows; the map's is 0 for "any map" when `map` is empty.
Result<std::pair<std::int64_t, std::int64_t>> Rows(Database& db, std::string_view object,
                                                   std::string_view map) {
  SEEKD_ASSIGN_OR_RETURN(auto object_row, ResolveObject(db, object));
  if (map.empty()) return std::make_pair(object_row, std::int64_t{0});
  SEEKD_ASSIGN_OR_RETURN(auto map_row, ResolveMap(db, map));
  return std::make_pair(object_row, map_row);
}

}  // namespace

namespace internal {

Status RecordMemory(Database& db, const Memory& memory) {
  for (const auto& s : memory.sightings) SEEKD_RETURN_IF_ERROR(RecordSighting(db, s));
  for (const auto& o : memory.outcomes) SEEKD_RETURN_IF_ERROR(RecordOutcome(db, o));
  return Status::Ok();
}

}  // namespace internal

Result<std::optional<Sighting>> MemoryRepository::LastSighting(std::string_view object,
                                                               std::string_view map) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto rows, Rows(db_, object, map));
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db_.Prepare(
          "SELECT o.name, s.map_id, s.location_name, s.x, s.y, s.seen_at, s.search_id, "
          "s.confidence, "
          "s.photo_id FROM sightings s JOIN objects o ON o.id = s.object_id WHERE s.object_id = ?1 "
          "AND (?2 = 0 OR s.map_id = ?2) ORDER BY s.seen_at DESC, s.id DESC LIMIT 1"));
  st.Bind(1, rows.first).Bind(2, rows.second);
  SEEKD_ASSIGN_OR_RETURN(auto found, st.Step());
  if (!found) return std::optional<Sighting>();
  Sighting s;
  s.object = st.ColumnText(0);
  s.map_id = FormatId("map", st.ColumnInt(1));
  s.location_name = st.ColumnText(2);
  s.x = st.ColumnDouble(3);
  s.y = st.ColumnDouble(4);
  s.seen_at_s = st.ColumnDouble(5);
  s.search_id = FormatId("search", st.ColumnInt(6));
  s.confidence = st.ColumnDouble(7);
  s.photo_id = st.ColumnText(8);
  return std::optional<Sighting>(std::move(s));
}

Result<std::vector<SearchOutcome>> MemoryRepository::Outcomes(std::string_view object,
                                                              std::string_view map) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto rows, Rows(db_, object, map));
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db_.Prepare(
          "SELECT r.search_id, o.name, r.map_id, r.ended_at, r.found_at, r.searched FROM "
          "search_outcomes r JOIN objects o ON o.id = r.object_id WHERE r.object_id = ?1 AND "
          "(?2 = 0 OR r.map_id = ?2) ORDER BY r.ended_at, r.search_id"));
  st.Bind(1, rows.first).Bind(2, rows.second);
  std::vector<SearchOutcome> out;
  Status parsed;
  SEEKD_RETURN_IF_ERROR(internal::ForEachRow(st, [&](Statement& row) {
    SearchOutcome o;
    o.search_id = FormatId("search", row.ColumnInt(0));
    o.object = row.ColumnText(1);
    o.map_id = FormatId("map", row.ColumnInt(2));
    o.ended_at_s = row.ColumnDouble(3);
    if (!row.ColumnIsNull(4)) o.found_at = row.ColumnText(4);
    const auto searched = nlohmann::json::parse(row.ColumnText(5), nullptr, false);
    if (searched.is_array()) {
      for (const auto& name : searched)
        if (name.is_string()) o.searched.push_back(name.get<std::string>());
    }
    out.push_back(std::move(o));
  }));
  return out;
}

}  // namespace seekd::storage
