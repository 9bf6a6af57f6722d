#include <cstring>
#include <string>

#include "internal.hpp"
#include "map_cache.hpp"
#include "seekd/storage/repositories.hpp"

namespace seekd::storage {
namespace {

using internal::Count;
using internal::ResolveMap;

constexpr const char* kMapColumns =
    "m.id, m.name, m.resolution, m.origin_x, m.origin_y, m.origin_yaw, m.width, m.height, "
    "m.negate, m.occupied_thresh, m.free_thresh, m.mode, m.free_cells, m.occupied_cells, "
    "m.unknown_cells, m.created_at, (SELECT COUNT(*) FROM locations l WHERE l.map_id = m.id)";

maps::MapMode ModeFromText(const std::string& text) {
  if (text == "scale") return maps::MapMode::kScale;
  if (text == "raw") return maps::MapMode::kRaw;
  return maps::MapMode::kTrinary;
}

MapRecord ReadMap(const Statement& st) {
  MapRecord m;
  m.id = FormatId("map", st.ColumnInt(0));
  m.name = st.ColumnText(1);
  m.info.resolution = st.ColumnDouble(2);
  m.info.origin_x = st.ColumnDouble(3);
  m.info.origin_y = st.ColumnDouble(4);
  m.info.origin_yaw = st.ColumnDouble(5);
  m.info.width = static_cast<int>(st.ColumnInt(6));
  m.info.height = static_cast<int>(st.ColumnInt(7));
  m.yaml.resolution = m.info.resolution;
  m.yaml.origin = {m.info.origin_x, m.info.origin_y, m.info.origin_yaw};
  m.yaml.negate = st.ColumnInt(8) != 0;
  m.yaml.occupied_thresh = st.ColumnDouble(9);
  m.yaml.free_thresh = st.ColumnDouble(10);
  m.yaml.mode = ModeFromText(st.ColumnText(11));
  m.counts.free = static_cast<std::uint64_t>(st.ColumnInt(12));
  m.counts.occupied = static_cast<std::uint64_t>(st.ColumnInt(13));
  m.counts.unknown = static_cast<std::uint64_t>(st.ColumnInt(14));
  m.created_at = st.ColumnText(15);
  m.location_count = static_cast<int>(st.ColumnInt(16));
  return m;
}

Result<MapRecord> GetByRow(Database& db, std::int64_t row) {
  return internal::GetRow(db, std::string("SELECT ") + kMapColumns + " FROM maps m WHERE m.id = ?",
                          row, "map", "map", ReadMap);
}

// From the cache while no committed change has come since it was read; from SQLite otherwise,
// and always inside a transaction or read scope (their reads may not be what is committed now).
template <typename Cache, typename Key, typename ReadFn>
auto Cached(Database& db, Cache& cache, Key key, ReadFn read) -> decltype(read()) {
  if (db.Holding()) return read();
  const std::uint64_t version = db.MapsVersion();  // before the read's snapshot is taken
  if (auto cached = cache.Get(version, key)) return *std::move(cached);
  auto value = read();
  if (value.ok()) cache.Put(version, std::move(key), *value);
  return value;
}

}  // namespace

Result<MapRecord> MapRepository::Create(const NewMap& map) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  {
    auto st = db_.Prepare("SELECT 1 FROM maps WHERE name = ?");
    if (!st.ok()) return st.status();
    st->Bind(1, map.name);
    SEEKD_ASSIGN_OR_RETURN(auto taken, st->Step());
    if (taken) return Status::AlreadyExists("a map named '" + map.name + "' exists");
  }
  const maps::GridInfo& info = map.grid.info();
  const maps::CellCounts counts = map.grid.Counts();
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db_.Prepare("INSERT INTO maps(name, resolution, origin_x, origin_y, origin_yaw, width, "
                  "height, negate, "
                  "occupied_thresh, free_thresh, mode, free_cells, occupied_cells, unknown_cells, "
                  "yaml, image, "
                  "grid, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                  "strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))"));
  const auto& cells = map.grid.cells();
  st.Bind(1, map.name)
      .Bind(2, info.resolution)
      .Bind(3, info.origin_x)
      .Bind(4, info.origin_y)
      .Bind(5, info.origin_yaw)
      .Bind(6, static_cast<std::int64_t>(info.width))
      .Bind(7, static_cast<std::int64_t>(info.height))
      .Bind(8, static_cast<std::int64_t>(map.yaml.negate))
      .Bind(9, map.yaml.occupied_thresh)
      .Bind(10, map.yaml.free_thresh)
      .Bind(11, maps::ToString(map.yaml.mode))
      .Bind(12, static_cast<std::int64_t>(counts.free))
      .Bind(13, static_cast<std::int64_t>(counts.occupied))
      .Bind(14, static_cast<std::int64_t>(counts.unknown))
      .Bind(15, map.yaml_text)
      .BindBlob(16, map.image)
      .BindBlob(17, std::string_view(reinterpret_cast<const char*>(cells.data()), cells.size()));
  SEEKD_RETURN_IF_ERROR(st.Run());
  const std::int64_t row = db_.LastInsertId();
  SEEKD_ASSIGN_OR_RETURN(auto record, GetByRow(db_, row));
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return record;
}

Result<MapRecord> MapRepository::Get(std::string_view reference) {
  return Cached(db_, db_.map_cache().by_reference, std::string(reference),
                [&] { return Read(reference); });
}

Result<MapRecord> MapRepository::Read(std::string_view reference) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto row, ResolveMap(db_, reference));
  return GetByRow(db_, row);
}

Result<Page<MapRecord>> MapRepository::List(const PageRequest& page) {
  return Cached(db_, db_.map_cache().pages, std::make_pair(page.after_row, page.limit),
                [&] { return ReadPage(page); });
}

Result<Page<MapRecord>> MapRepository::ReadPage(const PageRequest& page) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto st, db_.Prepare(std::string("SELECT ") + kMapColumns +
                                              " FROM maps m WHERE m.id > ? ORDER BY m.id LIMIT ?"));
  st.Bind(1, page.after_row).Bind(2, static_cast<std::int64_t>(page.limit) + 1);
  Page<MapRecord> out;
  std::int64_t last = 0;
  while (true) {
    SEEKD_ASSIGN_OR_RETURN(auto row, st.Step());
    if (!row) break;
    if (static_cast<int>(out.items.size()) == page.limit) {
      out.next_after_row = last;
      break;
    }
    last = st.ColumnInt(0);
    out.items.push_back(ReadMap(st));
  }
  return out;
}

Result<maps::OccupancyGrid> MapRepository::LoadGrid(std::string_view map_id) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto row, ResolveMap(db_, map_id));
  SEEKD_ASSIGN_OR_RETURN(auto record, GetByRow(db_, row));
  SEEKD_ASSIGN_OR_RETURN(auto st, db_.Prepare("SELECT grid FROM maps WHERE id = ?"));
  st.Bind(1, row);
  SEEKD_RETURN_IF_ERROR(st.Step().status());
  const std::string blob = st.ColumnBlob(0);
  if (blob.size() != static_cast<size_t>(record.info.width) * record.info.height) {
    return Status(StatusCode::kDataLoss,
                  "stored grid of map '" + record.id + "' has the wrong size");
  }
  std::vector<std::int8_t> cells(blob.size());
  std::memcpy(cells.data(), blob.data(), blob.size());
  return maps::OccupancyGrid(record.info, std::move(cells));
}

Result<MapSource> MapRepository::LoadSource(std::string_view map_id) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto row, ResolveMap(db_, map_id));
  SEEKD_ASSIGN_OR_RETURN(auto st, db_.Prepare("SELECT yaml, image FROM maps WHERE id = ?"));
  st.Bind(1, row);
  SEEKD_RETURN_IF_ERROR(st.Step().status());
  return MapSource{st.ColumnText(0), st.ColumnBlob(1)};
}

Result<int> MapRepository::Delete(std::string_view reference, bool force) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto row, ResolveMap(db_, reference));
  SEEKD_ASSIGN_OR_RETURN(const int locations,
                         Count(db_, "SELECT COUNT(*) FROM locations WHERE map_id = ?", row));
  // Even force never deletes a search that still drives a robot: the robot would stay owned by
  // a search that no longer exists.
  SEEKD_ASSIGN_OR_RETURN(auto live, db_.Prepare("SELECT id FROM searches WHERE map_id = ? AND "
                                                "state IN ('PENDING', 'PLANNING', 'RUNNING') "
                                                "ORDER BY id LIMIT 1"));
  live.Bind(1, row);
  SEEKD_ASSIGN_OR_RETURN(auto has_live, live.Step());
  if (has_live) {
    const std::string id = FormatId("search", live.ColumnInt(0));
    return Status::FailedPrecondition("search " + id + " is running on map " + Quoted(reference) +
                                      "; cancel it first (seekctl search cancel " + id +
                                      "), then delete the map");
  }
  SEEKD_ASSIGN_OR_RETURN(const int searches,
                         Count(db_, "SELECT COUNT(*) FROM searches WHERE map_id = ?", row));
  if ((locations > 0 || searches > 0) && !force) {
    return Status::FailedPrecondition(
        std::to_string(locations) + " location(s) and " + std::to_string(searches) +
        " search(es) refer to map " + Quoted(reference) +
        "; delete them first or pass force to delete them with the map");
  }
  SEEKD_ASSIGN_OR_RETURN(auto del_searches, db_.Prepare("DELETE FROM searches WHERE map_id = ?"));
  del_searches.Bind(1, row);
  SEEKD_RETURN_IF_ERROR(del_searches.Run());
  SEEKD_ASSIGN_OR_RETURN(auto del_locations, db_.Prepare("DELETE FROM locations WHERE map_id = ?"));
  del_locations.Bind(1, row);
  SEEKD_RETURN_IF_ERROR(del_locations.Run());
  SEEKD_ASSIGN_OR_RETURN(auto del_map, db_.Prepare("DELETE FROM maps WHERE id = ?"));
  del_map.Bind(1, row);
  SEEKD_RETURN_IF_ERROR(del_map.Run());
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return locations;
}

}  // namespace seekd::storage
