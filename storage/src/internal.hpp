#pragma once
// Helpers shared by the repositories. Callers hold the database lock.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "seekd/storage/database.hpp"
#include "seekd/storage/memory_repository.hpp"
#include "seekd/storage/records.hpp"

namespace seekd::storage::internal {

// Id or name -> row id; NOT_FOUND otherwise.
Result<std::int64_t> ResolveMap(Database& db, std::string_view reference);
Result<std::int64_t> ResolveObject(Database& db, std::string_view reference);
// "loc-N" -> row id when that location exists; NOT_FOUND otherwise.
Result<std::int64_t> ResolveLocation(Database& db, std::string_view id);

// The object's row id, creating it when missing; `created` gets the names of new objects.
Result<std::int64_t> EnsureObject(Database& db, const std::string& name,
                                  std::vector<std::string>* created);

// An object's categories as stored: comma-separated in the order given.
std::string JoinCategories(const std::vector<std::string>& categories);
std::vector<std::string> SplitCategories(const std::string& joined);
// Replaces the categories of the object in `row`.
[[nodiscard]] Status StoreCategories(Database& db, std::int64_t row,
                                     const std::vector<std::string>& categories);

// Stores what an event adds to the memory of objects (in the caller's transaction).
Status RecordMemory(Database& db, const Memory& memory);

// Steps a statement through all its rows, calling `on_row` for each.
template <typename F>
Status ForEachRow(Statement& st, F&& on_row) {
  while (true) {
    auto row = st.Step();
    if (!row.ok()) return row.status();
    if (!*row) return Status::Ok();
    on_row(st);
  }
}

// The count a "SELECT COUNT(*) ... WHERE x = ?" query gives for `row`.
Result<int> Count(Database& db, const std::string& select, std::int64_t row);

// The one row `select` finds for `row` (its only parameter), read by `read`; NOT_FOUND naming
// it as `noun` and its id ("no map 'map-3'") when there is none.
template <typename Read>
auto GetRow(Database& db, const std::string& select, std::int64_t row, std::string_view noun,
            std::string_view id_kind, Read read)
    -> Result<decltype(read(std::declval<Statement&>()))> {
  SEEKD_ASSIGN_OR_RETURN(auto st, db.Prepare(select));
  st.Bind(1, row);
  SEEKD_ASSIGN_OR_RETURN(auto found, st.Step());
  if (!found) {
    return Status::NotFound("no " + std::string(noun) + " '" + FormatId(id_kind, row) + "'");
  }
  return read(st);
}

}  // namespace seekd::storage::internal
