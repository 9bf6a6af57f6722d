#include "seekd/storage/token_repository.hpp"

#include "internal.hpp"
#include "seekd/storage/records.hpp"

namespace seekd::storage {
namespace {

using internal::ForEachRow;

constexpr const char* kColumns =
    "id, name, role, secret_sha256, created_at, COALESCE(last_used_at, ''), "
    "COALESCE(revoked_at, '')";

TokenRecord Read(const Statement& st) {
  return {FormatId("tok", st.ColumnInt(0)),
          st.ColumnText(1),
          st.ColumnText(2),
          st.ColumnBlob(3),
          st.ColumnText(4),
          st.ColumnText(5),
          st.ColumnText(6)};
}

// The row of a token given by id ("tok-N") or name; NOT_FOUND otherwise.
Result<std::int64_t> Resolve(Database& db, std::string_view reference) {
  SEEKD_ASSIGN_OR_RETURN(auto st, db.Prepare("SELECT id FROM tokens WHERE id = ? OR name = ?"));
  st.Bind(1, ParseId("tok", reference).value_or(-1)).Bind(2, reference);
  SEEKD_ASSIGN_OR_RETURN(auto found, st.Step());
  if (!found) return Status::NotFound("no token " + Quoted(reference));
  return st.ColumnInt(0);
}

Result<TokenRecord> GetByRow(Database& db, std::int64_t row) {
  return internal::GetRow(db, std::string("SELECT ") + kColumns + " FROM tokens WHERE id = ?", row,
                          "token", "tok", Read);
}

}  // namespace

Result<TokenRecord> TokenRepository::Create(std::string_view name, std::string_view role,
                                            std::string_view secret_sha256) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto taken, db_.Prepare("SELECT 1 FROM tokens WHERE name = ?"));
  taken.Bind(1, name);
  SEEKD_ASSIGN_OR_RETURN(auto found, taken.Step());
  if (found) return Status::AlreadyExists("a token named " + Quoted(name) + " exists");
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db_.Prepare("INSERT INTO tokens(name, role, secret_sha256, created_at) VALUES (?, ?, ?, "
                  "strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))"));
  st.Bind(1, name).Bind(2, role).BindBlob(3, secret_sha256);
  SEEKD_RETURN_IF_ERROR(st.Run());
  SEEKD_ASSIGN_OR_RETURN(auto record, GetByRow(db_, db_.LastInsertId()));
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return record;
}

Result<std::vector<TokenRecord>> TokenRepository::List() {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(
      auto st, db_.Prepare(std::string("SELECT ") + kColumns + " FROM tokens ORDER BY id"));
  std::vector<TokenRecord> out;
  SEEKD_RETURN_IF_ERROR(ForEachRow(st, [&](const Statement& row) { out.push_back(Read(row)); }));
  return out;
}

Result<TokenRecord> TokenRepository::Revoke(std::string_view reference) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto row, Resolve(db_, reference));
  SEEKD_ASSIGN_OR_RETURN(
      auto st, db_.Prepare("UPDATE tokens SET revoked_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') "
                           "WHERE id = ? AND revoked_at IS NULL"));
  st.Bind(1, row);
  SEEKD_RETURN_IF_ERROR(st.Run());
  SEEKD_ASSIGN_OR_RETURN(auto record, GetByRow(db_, row));
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return record;
}

Status TokenRepository::Touch(const std::vector<std::string>& ids) {
  if (ids.empty()) return Status::Ok();
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  for (const auto& id : ids) {
    auto row = ParseId("tok", id);
    if (!row) continue;
    SEEKD_ASSIGN_OR_RETURN(
        auto one,
        db_.Prepare(
            "UPDATE tokens SET last_used_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?"));
    one.Bind(1, *row);
    SEEKD_RETURN_IF_ERROR(one.Run());
  }
  return tx.Commit();
}

}  // namespace seekd::storage
