#include <algorithm>
#include <string>
#include <vector>

#include "internal.hpp"
#include "seekd/storage/repositories.hpp"

namespace seekd::storage {
namespace {

using internal::Count;
using internal::ForEachRow;
using internal::JoinCategories;
using internal::SplitCategories;
using internal::ResolveLocation;
using internal::ResolveObject;

constexpr const char* kPriorSelect =
    "SELECT l.id, l.name, l.map_id, o.name, p.category FROM priors p "
    "JOIN locations l ON l.id = p.location_id JOIN objects o ON o.id = p.object_id ";

// id, name, categories
ObjectRecord ReadObject(const Statement& st) {
  return {FormatId("obj", st.ColumnInt(0)), st.ColumnText(1), SplitCategories(st.ColumnText(2))};
}

PriorRecord ReadPrior(const Statement& st) {
  PriorRecord p;
  p.location_id = FormatId("loc", st.ColumnInt(0));
  p.location_name = st.ColumnText(1);
  p.map_id = FormatId("map", st.ColumnInt(2));
  p.object = st.ColumnText(3);
  p.category = ParsePriorCategory(st.ColumnText(4)).value_or(PriorCategory::kImpossible);
  return p;
}

}  // namespace

Result<ObjectRecord> ObjectRepository::Create(std::string_view name,
                                             const std::vector<std::string>& categories) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto taken, db_.Prepare("SELECT 1 FROM objects WHERE name = ?"));
  taken.Bind(1, name);
  SEEKD_ASSIGN_OR_RETURN(auto found, taken.Step());
  if (found) return Status::AlreadyExists("an object named '" + std::string(name) + "' exists");
  SEEKD_ASSIGN_OR_RETURN(auto st,
                         db_.Prepare("INSERT INTO objects(name, categories) VALUES (?, ?)"));
  st.Bind(1, name).Bind(2, JoinCategories(categories));
  SEEKD_RETURN_IF_ERROR(st.Run());
  ObjectRecord record{FormatId("obj", db_.LastInsertId()), std::string(name), categories};
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return record;
}

Result<ObjectRecord> ObjectRepository::Get(std::string_view reference) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto row, ResolveObject(db_, reference));
  SEEKD_ASSIGN_OR_RETURN(auto st,
                         db_.Prepare("SELECT id, name, categories FROM objects WHERE id = ?"));
  st.Bind(1, row);
  SEEKD_RETURN_IF_ERROR(st.Step().status());
  return ReadObject(st);
}

Result<ObjectRecord> ObjectRepository::SetCategories(std::string_view reference,
                                                     const std::vector<std::string>& categories) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto row, ResolveObject(db_, reference));
  SEEKD_RETURN_IF_ERROR(internal::StoreCategories(db_, row, categories));
  SEEKD_ASSIGN_OR_RETURN(auto name, db_.Prepare("SELECT name FROM objects WHERE id = ?"));
  name.Bind(1, row);
  if (auto found = name.Step(); !found.ok()) return found.status();
  ObjectRecord record{FormatId("obj", row), name.ColumnText(0), categories};
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return record;
}

Result<Page<ObjectRecord>> ObjectRepository::List(const PageRequest& page) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db_.Prepare("SELECT id, name, categories FROM objects WHERE id > ? ORDER BY id LIMIT ?"));
  st.Bind(1, page.after_row).Bind(2, static_cast<std::int64_t>(page.limit) + 1);
  Page<ObjectRecord> out;
  std::vector<std::int64_t> rows;
  SEEKD_RETURN_IF_ERROR(ForEachRow(st, [&](const Statement& row) {
    rows.push_back(row.ColumnInt(0));
    out.items.push_back(ReadObject(row));
  }));
  if (static_cast<int>(out.items.size()) > page.limit) {
    out.items.resize(page.limit);
    out.next_after_row = rows[page.limit - 1];
  }
  return out;
}

Result<int> ObjectRepository::Delete(std::string_view reference, bool force) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto row, ResolveObject(db_, reference));
  SEEKD_ASSIGN_OR_RETURN(const int priors,
                         Count(db_, "SELECT COUNT(*) FROM priors WHERE object_id = ?", row));
  if (priors > 0 && !force) {
    return Status::FailedPrecondition(std::to_string(priors) + " prior(s) name object '" +
                                      std::string(reference) +
                                      "'; clear them first or pass force to delete them too");
  }
  for (const char* sql :
       {"DELETE FROM priors WHERE object_id = ?", "DELETE FROM objects WHERE id = ?"}) {
    SEEKD_ASSIGN_OR_RETURN(auto st, db_.Prepare(sql));
    st.Bind(1, row);
    SEEKD_RETURN_IF_ERROR(st.Run());
  }
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return priors;
}

Result<PriorRecord> ObjectRepository::SetPrior(std::string_view location_id,
                                               std::string_view object,
                                               std::optional<PriorCategory> category) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto location_row, ResolveLocation(db_, location_id));
  SEEKD_ASSIGN_OR_RETURN(auto object_row, ResolveObject(db_, object));
  auto st =
      category
          ? db_.Prepare(
                "INSERT INTO priors(location_id, object_id, category) VALUES (?, ?, ?) "
                "ON CONFLICT(location_id, object_id) DO UPDATE SET category = excluded.category")
          : db_.Prepare("DELETE FROM priors WHERE location_id = ? AND object_id = ?");
  if (!st.ok()) return st.status();
  st->Bind(1, location_row).Bind(2, object_row);
  if (category) st->Bind(3, ToString(*category));
  SEEKD_RETURN_IF_ERROR(st->Run());

  SEEKD_ASSIGN_OR_RETURN(auto info, db_.Prepare("SELECT l.id, l.name, l.map_id, o.name FROM "
                                                "locations l, objects o WHERE l.id = ? AND o.id = "
                                                "?"));
  info.Bind(1, location_row).Bind(2, object_row);
  if (auto r = info.Step(); !r.ok()) return r.status();
  PriorRecord record;
  record.location_id = FormatId("loc", info.ColumnInt(0));
  record.location_name = info.ColumnText(1);
  record.map_id = FormatId("map", info.ColumnInt(2));
  record.object = info.ColumnText(3);
  record.category = category.value_or(PriorCategory::kImpossible);
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return record;
}

Result<std::vector<PriorRecord>> ObjectRepository::GetPriors(std::string_view location_id,
                                                             std::string_view object) {
  auto read = db_.Read();
  std::int64_t location_row = 0, object_row = 0;
  if (!location_id.empty()) {
    auto r = ResolveLocation(db_, location_id);
    if (!r.ok()) return r.status();
    location_row = *r;
  }
  if (!object.empty()) {
    SEEKD_ASSIGN_OR_RETURN(auto r, ResolveObject(db_, object));
    object_row = r;
  }
  SEEKD_ASSIGN_OR_RETURN(
      auto st, db_.Prepare(std::string(kPriorSelect) +
                           "WHERE (?1 = 0 OR p.location_id = ?1) AND (?2 = 0 OR p.object_id = ?2) "
                           "ORDER BY l.id, o.name"));
  st.Bind(1, location_row).Bind(2, object_row);
  std::vector<PriorRecord> out;
  SEEKD_RETURN_IF_ERROR(
      ForEachRow(st, [&](const Statement& row) { out.push_back(ReadPrior(row)); }));
  return out;
}

}  // namespace seekd::storage
