#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "internal.hpp"
#include "seekd/storage/repositories.hpp"

namespace seekd::storage {
namespace {

using internal::EnsureObject;
using internal::ForEachRow;
using internal::ResolveLocation;
using internal::ResolveMap;

std::string PolygonToJson(const maps::Polygon& polygon) {
  nlohmann::json ring = nlohmann::json::array();
  for (const auto& v : polygon) ring.push_back({v.x(), v.y()});
  return ring.dump();
}

maps::Polygon PolygonFromJson(const std::string& text) {
  maps::Polygon polygon;
  const auto ring = nlohmann::json::parse(text, nullptr, false);
  if (!ring.is_array()) return polygon;
  for (const auto& v : ring) polygon.emplace_back(v[0].get<double>(), v[1].get<double>());
  return polygon;
}

Status LoadPriors(Database& db, std::int64_t location_row, maps::LocationSpec& spec) {
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db.Prepare("SELECT o.name, p.category FROM priors p JOIN objects o ON o.id = p.object_id "
                 "WHERE p.location_id = ? ORDER BY o.name"));
  st.Bind(1, location_row);
  return ForEachRow(st, [&](const Statement& row) {
    spec.priors[row.ColumnText(0)] =
        ParsePriorCategory(row.ColumnText(1)).value_or(PriorCategory::kImpossible);
  });
}

// Reads the locations a query selects (columns id, map_id, name, height_m, polygon, levels).
// DATA_LOSS for levels that do not read back.
Result<std::vector<LocationRecord>> ReadLocations(Database& db, Statement& st,
                                                  std::vector<std::int64_t>* rows = nullptr) {
  std::vector<LocationRecord> out;
  std::vector<std::int64_t> ids;
  Status levels_read;
  SEEKD_RETURN_IF_ERROR(ForEachRow(st, [&](const Statement& row) {
    LocationRecord r;
    ids.push_back(row.ColumnInt(0));
    r.id = FormatId("loc", row.ColumnInt(0));
    r.map_id = FormatId("map", row.ColumnInt(1));
    r.spec.name = row.ColumnText(2);
    r.spec.height_m = row.ColumnDouble(3);
    r.spec.polygon = PolygonFromJson(row.ColumnText(4));
    auto levels = maps::ParseLevelsJson(row.ColumnText(5));
    if (levels.ok()) {
      r.spec.levels = std::move(levels).value();
    } else if (levels_read.ok()) {
      levels_read =
          Status(StatusCode::kDataLoss, "the stored levels of location '" + r.id +
                                            "' do not read: " + levels.status().message());
    }
    out.push_back(std::move(r));
  }));
  SEEKD_RETURN_IF_ERROR(levels_read);
  for (size_t i = 0; i < out.size(); ++i)
    SEEKD_RETURN_IF_ERROR(LoadPriors(db, ids[i], out[i].spec));
  if (rows != nullptr) *rows = std::move(ids);
  return out;
}

Result<LocationRecord> GetByRow(Database& db, std::int64_t row) {
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db.Prepare("SELECT id, map_id, name, height_m, polygon, levels FROM locations WHERE id = ?"));
  st.Bind(1, row);
  SEEKD_ASSIGN_OR_RETURN(auto records, ReadLocations(db, st));
  if (records.empty()) return Status::NotFound("no location '" + FormatId("loc", row) + "'");
  return std::move(records.front());
}

Status CheckNameFree(Database& db, std::int64_t map_row, const std::string& name,
                     std::int64_t except_row) {
  SEEKD_ASSIGN_OR_RETURN(
      auto st, db.Prepare("SELECT id FROM locations WHERE map_id = ? AND name = ? AND id != ?"));
  st.Bind(1, map_row).Bind(2, name).Bind(3, except_row);
  SEEKD_ASSIGN_OR_RETURN(auto taken, st.Step());
  if (taken) {
    return Status::AlreadyExists("map '" + FormatId("map", map_row) +
                                 "' already has a location named '" + name + "'");
  }
  return Status::Ok();
}

Status WritePriors(Database& db, std::int64_t location_row, const maps::LocationSpec& spec,
                   std::vector<std::string>* created) {
  SEEKD_ASSIGN_OR_RETURN(auto del, db.Prepare("DELETE FROM priors WHERE location_id = ?"));
  del.Bind(1, location_row);
  SEEKD_RETURN_IF_ERROR(del.Run());
  for (const auto& [object, category] : spec.priors) {
    SEEKD_ASSIGN_OR_RETURN(auto object_row, EnsureObject(db, object, created));
    SEEKD_ASSIGN_OR_RETURN(
        auto st,
        db.Prepare("INSERT INTO priors(location_id, object_id, category) VALUES (?, ?, ?)"));
    st.Bind(1, location_row).Bind(2, object_row).Bind(3, ToString(category));
    SEEKD_RETURN_IF_ERROR(st.Run());
  }
  return Status::Ok();
}

Result<std::int64_t> Insert(Database& db, std::int64_t map_row, const maps::LocationSpec& spec,
                            std::vector<std::string>* created) {
  SEEKD_RETURN_IF_ERROR(CheckNameFree(db, map_row, spec.name, 0));
  auto st = db.Prepare(
      "INSERT INTO locations(map_id, name, height_m, polygon, levels) VALUES (?, ?, ?, ?, ?)");
  if (!st.ok()) return st.status();
  st->Bind(1, map_row)
      .Bind(2, spec.name)
      .Bind(3, spec.height_m)
      .Bind(4, PolygonToJson(spec.polygon))
      .Bind(5, maps::WriteLevelsJson(spec.levels));
  SEEKD_RETURN_IF_ERROR(st->Run());
  const std::int64_t row = db.LastInsertId();
  SEEKD_RETURN_IF_ERROR(WritePriors(db, row, spec, created));
  return row;
}

}  // namespace

Result<LocationRecord> LocationRepository::Create(std::string_view map_id,
                                                  const maps::LocationSpec& spec) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto map_row, ResolveMap(db_, map_id));
  SEEKD_ASSIGN_OR_RETURN(auto row, Insert(db_, map_row, spec, nullptr));
  SEEKD_ASSIGN_OR_RETURN(auto record, GetByRow(db_, row));
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return record;
}

Result<LocationRecord> LocationRepository::Get(std::string_view id) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto row, ResolveLocation(db_, id));
  return GetByRow(db_, row);
}

Result<Page<LocationRecord>> LocationRepository::List(std::string_view map_id,
                                                      const PageRequest& page) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto map_row, ResolveMap(db_, map_id));
  SEEKD_ASSIGN_OR_RETURN(auto st, db_.Prepare("SELECT id, map_id, name, height_m, polygon, levels "
                                              "FROM locations WHERE map_id = ? AND id > ? "
                                              "ORDER BY id LIMIT ?"));
  st.Bind(1, map_row).Bind(2, page.after_row).Bind(3, static_cast<std::int64_t>(page.limit) + 1);
  std::vector<std::int64_t> rows;
  SEEKD_ASSIGN_OR_RETURN(auto records, ReadLocations(db_, st, &rows));
  Page<LocationRecord> out;
  out.items = std::move(records);
  if (static_cast<int>(out.items.size()) > page.limit) {
    out.items.resize(page.limit);
    out.next_after_row = rows[page.limit - 1];
  }
  return out;
}

Result<std::vector<LocationRecord>> LocationRepository::ListAll(std::string_view map_id) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto map_row, ResolveMap(db_, map_id));
  SEEKD_ASSIGN_OR_RETURN(auto st,
                         db_.Prepare("SELECT id, map_id, name, height_m, polygon, levels FROM "
                                     "locations WHERE map_id = ? ORDER BY id"));
  st.Bind(1, map_row);
  return ReadLocations(db_, st);
}

Result<LocationRecord> LocationRepository::Update(std::string_view id,
                                                  const maps::LocationSpec& spec) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto row, ResolveLocation(db_, id));
  SEEKD_ASSIGN_OR_RETURN(auto current, GetByRow(db_, row));
  const auto map_row = ParseId("map", current.map_id).value_or(0);
  SEEKD_RETURN_IF_ERROR(CheckNameFree(db_, map_row, spec.name, row));
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db_.Prepare(
          "UPDATE locations SET name = ?, height_m = ?, polygon = ?, levels = ? WHERE id = ?"));
  st.Bind(1, spec.name)
      .Bind(2, spec.height_m)
      .Bind(3, PolygonToJson(spec.polygon))
      .Bind(4, maps::WriteLevelsJson(spec.levels))
      .Bind(5, row);
  SEEKD_RETURN_IF_ERROR(st.Run());
  SEEKD_RETURN_IF_ERROR(WritePriors(db_, row, spec, nullptr));
  SEEKD_ASSIGN_OR_RETURN(auto record, GetByRow(db_, row));
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return record;
}

Status LocationRepository::Delete(std::string_view id) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto row, ResolveLocation(db_, id));
  SEEKD_ASSIGN_OR_RETURN(auto st, db_.Prepare("DELETE FROM locations WHERE id = ?"));
  st.Bind(1, row);
  SEEKD_RETURN_IF_ERROR(st.Run());
  return tx.Commit();
}

Result<ImportResult> LocationRepository::Import(std::string_view map_id,
                                                const std::vector<maps::LocationSpec>& specs,
                                                bool replace_existing,
                                                const maps::ObjectCategories& categories) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto map_row, ResolveMap(db_, map_id));
  if (replace_existing) {
    SEEKD_ASSIGN_OR_RETURN(auto del, db_.Prepare("DELETE FROM locations WHERE map_id = ?"));
    del.Bind(1, map_row);
    SEEKD_RETURN_IF_ERROR(del.Run());
  }
  ImportResult result;
  std::vector<std::int64_t> rows;
  for (size_t i = 0; i < specs.size(); ++i) {
    auto row = Insert(db_, map_row, specs[i], &result.created_objects);
    if (!row.ok()) {
      return row.status().WithPrefix("feature " + std::to_string(i) + " ('" + specs[i].name + "')");
    }
    rows.push_back(*row);
  }
  for (const auto& [name, words] : categories) {
    SEEKD_ASSIGN_OR_RETURN(auto object, internal::EnsureObject(db_, name, &result.created_objects));
    SEEKD_RETURN_IF_ERROR(
        internal::StoreCategories(db_, object, words).WithPrefix("objects." + name));
  }
  for (std::int64_t row : rows) {
    SEEKD_ASSIGN_OR_RETURN(auto record, GetByRow(db_, row));
    result.locations.push_back(std::move(record));
  }
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return result;
}

}  // namespace seekd::storage
