#include "internal.hpp"

#include <algorithm>

namespace seekd::storage::internal {
namespace {

Result<std::int64_t> ResolveByIdOrName(Database& db, std::string_view kind, std::string_view table,
                                       std::string_view reference) {
  if (auto row = ParseId(kind, reference)) {
    auto st = db.Prepare("SELECT id FROM " + std::string(table) + " WHERE id = ?");
    if (!st.ok()) return st.status();
    st->Bind(1, *row);
    auto found = st->Step();
    if (!found.ok()) return found.status();
    if (*found) return *row;
  }
  SEEKD_ASSIGN_OR_RETURN(auto st,
                         db.Prepare("SELECT id FROM " + std::string(table) + " WHERE name = ?"));
  st.Bind(1, reference);
  SEEKD_ASSIGN_OR_RETURN(auto found, st.Step());
  if (!found) {
    const std::string what = kind == "map" ? "map" : "object";
    return Status::NotFound("no " + what + " " + Quoted(reference));
  }
  return st.ColumnInt(0);
}

}  // namespace

Result<std::int64_t> ResolveMap(Database& db, std::string_view reference) {
  return ResolveByIdOrName(db, "map", "maps", reference);
}

Result<std::int64_t> ResolveObject(Database& db, std::string_view reference) {
  return ResolveByIdOrName(db, "obj", "objects", reference);
}

Result<std::int64_t> ResolveLocation(Database& db, std::string_view id) {
  const auto row = ParseId("loc", id);
  if (row) {
    SEEKD_ASSIGN_OR_RETURN(auto st, db.Prepare("SELECT id FROM locations WHERE id = ?"));
    st.Bind(1, *row);
    SEEKD_ASSIGN_OR_RETURN(auto found, st.Step());
    if (found) return *row;
  }
  return Status::NotFound("no location " + Quoted(id));
}

Result<std::int64_t> EnsureObject(Database& db, const std::string& name,
                                  std::vector<std::string>* created) {
  SEEKD_ASSIGN_OR_RETURN(auto st, db.Prepare("SELECT id FROM objects WHERE name = ?"));
  st.Bind(1, name);
  SEEKD_ASSIGN_OR_RETURN(auto found, st.Step());
  if (found) return st.ColumnInt(0);
  SEEKD_ASSIGN_OR_RETURN(auto insert, db.Prepare("INSERT INTO objects(name) VALUES (?)"));
  insert.Bind(1, name);
  SEEKD_RETURN_IF_ERROR(insert.Run());
  if (created != nullptr) created->push_back(name);
  return db.LastInsertId();
}

std::string JoinCategories(const std::vector<std::string>& categories) {
  std::string out;
  for (const auto& c : categories) out += (out.empty() ? "" : ",") + c;
  return out;
}

std::vector<std::string> SplitCategories(const std::string& joined) {
  std::vector<std::string> out;
  for (size_t start = 0; start < joined.size();) {
    const size_t end = std::min(joined.find(',', start), joined.size());
    out.push_back(joined.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

Status StoreCategories(Database& db, std::int64_t row, const std::vector<std::string>& categories) {
  SEEKD_ASSIGN_OR_RETURN(auto st, db.Prepare("UPDATE objects SET categories = ? WHERE id = ?"));
  st.Bind(1, JoinCategories(categories)).Bind(2, row);
  return st.Run();
}

Result<int> Count(Database& db, const std::string& select, std::int64_t row) {
  SEEKD_ASSIGN_OR_RETURN(auto st, db.Prepare(select));
  st.Bind(1, row);
  SEEKD_RETURN_IF_ERROR(st.Step().status());
  return static_cast<int>(st.ColumnInt(0));
}

}  // namespace seekd::storage::internal
