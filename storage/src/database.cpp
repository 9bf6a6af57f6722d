#include "seekd/storage/database.hpp"

#include <spdlog/spdlog.h>
#include <sqlite3.h>

#include <algorithm>
#include <cerrno>

namespace seekd::storage {
namespace {

Status SqliteError(sqlite3* db, std::string_view what) {
  const int code = sqlite3_extended_errcode(db);
  std::string message = std::string(what) + ": " + sqlite3_errmsg(db);
  // A full disk (or the configured size cap): nothing was written; retry once space is freed.
  if ((code & 0xff) == SQLITE_FULL || sqlite3_system_errno(db) == ENOSPC) {
    return Status::ResourceExhausted("disk full: the database cannot grow (" + message + ")");
  }
  if ((code & 0xff) == SQLITE_READONLY) {
    return Status::FailedPrecondition("the database is read-only (" + message + ")");
  }
  if (code == SQLITE_CONSTRAINT_UNIQUE || code == SQLITE_CONSTRAINT_PRIMARYKEY) {
    return Status::AlreadyExists(message);
  }
  if ((code & 0xff) == SQLITE_CONSTRAINT) return Status::FailedPrecondition(message);
  if ((code & 0xff) == SQLITE_BUSY || (code & 0xff) == SQLITE_LOCKED) {
    return Status::Unavailable(message);
  }
  return Status::Internal(message);
}

}  // namespace

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_),
      stmt_(other.stmt_),
      in_use_(other.in_use_),
      bind_error_(std::move(other.bind_error_)) {
  other.stmt_ = nullptr;
  other.in_use_ = nullptr;
}

Statement::~Statement() {
  if (stmt_ == nullptr) return;
  if (in_use_ == nullptr) {
    sqlite3_finalize(stmt_);
    return;
  }
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
  *in_use_ = false;
}

Statement& Statement::Bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK && bind_error_.ok()) {
    bind_error_ = SqliteError(db_, "bind");
  }
  return *this;
}

Statement& Statement::Bind(int index, double value) {
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK && bind_error_.ok()) {
    bind_error_ = SqliteError(db_, "bind");
  }
  return *this;
}

Statement& Statement::Bind(int index, std::string_view text) {
  // An empty view may have a null data pointer, which SQLite would bind as NULL.
  if (sqlite3_bind_text64(stmt_, index, text.data() ? text.data() : "", text.size(),
                          SQLITE_TRANSIENT, SQLITE_UTF8) != SQLITE_OK &&
      bind_error_.ok()) {
    bind_error_ = SqliteError(db_, "bind");
  }
  return *this;
}

Statement& Statement::BindBlob(int index, std::string_view bytes) {
  if (sqlite3_bind_blob64(stmt_, index, bytes.data() ? bytes.data() : "", bytes.size(),
                          SQLITE_TRANSIENT) != SQLITE_OK &&
      bind_error_.ok()) {
    bind_error_ = SqliteError(db_, "bind");
  }
  return *this;
}

Statement& Statement::BindNull(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK && bind_error_.ok()) {
    bind_error_ = SqliteError(db_, "bind");
  }
  return *this;
}

Result<bool> Statement::Step() {
  if (!bind_error_.ok()) return bind_error_;
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return SqliteError(db_, "statement");
}

Status Statement::Run() {
  while (true) {
    auto row = Step();
    if (!row.ok()) return row.status();
    if (!*row) return Status::Ok();
  }
}

std::int64_t Statement::ColumnInt(int index) const { return sqlite3_column_int64(stmt_, index); }
double Statement::ColumnDouble(int index) const { return sqlite3_column_double(stmt_, index); }
bool Statement::ColumnIsNull(int index) const {
  return sqlite3_column_type(stmt_, index) == SQLITE_NULL;
}

std::string Statement::ColumnText(int index) const {
  const auto* p = sqlite3_column_text(stmt_, index);
  const int n = sqlite3_column_bytes(stmt_, index);
  return p ? std::string(reinterpret_cast<const char*>(p), n) : std::string();
}

std::string Statement::ColumnBlob(int index) const {
  const void* p = sqlite3_column_blob(stmt_, index);
  const int n = sqlite3_column_bytes(stmt_, index);
  return p ? std::string(static_cast<const char*>(p), n) : std::string();
}

Transaction::Transaction(Database& db) : db_(db), lock_(db.mutex_) {
  begin_status_ = db_.Exec("BEGIN IMMEDIATE");
  done_ = !begin_status_.ok();
}

Transaction::~Transaction() {
  // SQLite ends a transaction itself on some errors (SQLITE_FULL among them).
  if (!done_ && sqlite3_get_autocommit(db_.db_) == 0) {
    if (sqlite3_exec(db_.db_, "ROLLBACK", nullptr, nullptr, nullptr) != SQLITE_OK) {
      spdlog::error("storage: rollback failed: {}", sqlite3_errmsg(db_.db_));
    }
  }
}

Status Transaction::Commit() {
  if (done_) return Status::Internal("transaction already finished");
  Status s = db_.Exec("COMMIT");
  if (s.ok()) done_ = true;
  return s;
}

Result<std::unique_ptr<Database>> Database::Open(const std::filesystem::path& path,
                                                 const std::vector<Migration>& migrations,
                                                 std::int64_t max_bytes) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  sqlite3* handle = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &handle,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    std::string message = handle ? sqlite3_errmsg(handle) : "out of memory";
    sqlite3_close(handle);
    return Status::Unavailable("cannot open database '" + path.string() + "': " + message);
  }
  std::unique_ptr<Database> db(new Database(handle, path));
  sqlite3_busy_timeout(handle, 5000);
  for (const char* pragma :
       {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL", "PRAGMA foreign_keys=ON",
        // Checkpoints every 1000 pages (SQLite's default), and the WAL file is cut back to
        // 16 MB after each, so sustained writes do not leave it growing.
        "PRAGMA wal_autocheckpoint=1000", "PRAGMA journal_size_limit=16777216"}) {
    auto st = db->Prepare(pragma);
    if (!st.ok()) return st.status().WithPrefix("cannot configure database");
    auto row = st->Step();
    if (!row.ok()) {
      return Status::Unavailable("cannot configure database '" + path.string() +
                                 "': " + row.status().message());
    }
  }
  if (Status s = db->Migrate(migrations); !s.ok()) return s;
  if (max_bytes > 0) SEEKD_RETURN_IF_ERROR(db->CapSize(max_bytes));
  return db;
}

Status Database::CapSize(std::int64_t max_bytes) {
  auto page_size = Prepare("PRAGMA page_size");
  if (!page_size.ok()) return page_size.status();
  auto row = page_size->Step();
  if (!row.ok()) return row.status();
  const std::int64_t pages = std::max<std::int64_t>(1, max_bytes / page_size->ColumnInt(0));
  // SQLite keeps the cap at or above the current size: a database over it cannot grow at all.
  auto cap = Prepare("PRAGMA max_page_count = " + std::to_string(pages));
  if (!cap.ok()) return cap.status();
  row = cap->Step();
  if (!row.ok()) return row.status();
  spdlog::info("storage: database size capped at {} pages ({} bytes)", cap->ColumnInt(0),
               cap->ColumnInt(0) * page_size->ColumnInt(0));
  return Status::Ok();
}

Database::~Database() {
  for (auto& [sql, cached] : statements_) sqlite3_finalize(cached.stmt);
  sqlite3_close_v2(db_);
}

Result<Statement> Database::Prepare(std::string_view sql) {
  auto it = statements_.find(sql);
  if (it != statements_.end() && !it->second.in_use) {
    it->second.in_use = true;
    return Statement(db_, it->second.stmt, &it->second.in_use);
  }
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr) !=
      SQLITE_OK) {
    return Status::Internal(std::string("cannot prepare SQL: ") + sqlite3_errmsg(db_));
  }
  constexpr std::size_t kMaxCached = 256;  // SQL texts built with values are not worth keeping
  if (it == statements_.end() && stmt != nullptr && statements_.size() < kMaxCached) {
    Cached& cached = statements_[std::string(sql)];
    cached = {stmt, true};
    return Statement(db_, stmt, &cached.in_use);
  }
  return Statement(db_, stmt);
}

Status Database::Exec(std::string_view sql) {
  const std::string text(sql);
  char* error = nullptr;
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    Status s = SqliteError(db_, "SQL");
    sqlite3_free(error);
    return s;
  }
  return Status::Ok();
}

std::int64_t Database::LastInsertId() const { return sqlite3_last_insert_rowid(db_); }
int Database::Changes() const { return sqlite3_changes(db_); }

Result<std::vector<int>> Database::AppliedMigrations() {
  auto lock = Lock();
  auto st = Prepare("SELECT version FROM schema_migrations ORDER BY version");
  if (!st.ok()) return st.status();
  std::vector<int> versions;
  while (true) {
    auto row = st->Step();
    if (!row.ok()) return row.status();
    if (!*row) break;
    versions.push_back(static_cast<int>(st->ColumnInt(0)));
  }
  return versions;
}

Status Database::Migrate(const std::vector<Migration>& migrations) {
  SEEKD_RETURN_IF_ERROR(
      Exec("CREATE TABLE IF NOT EXISTS schema_migrations ("
           " version INTEGER PRIMARY KEY, name TEXT NOT NULL, applied_at TEXT NOT NULL)"));
  auto applied = AppliedMigrations();
  if (!applied.ok()) return applied.status();
  const int current = applied->empty() ? 0 : applied->back();
  // As SQLite prescribes for migrations that rebuild a table: foreign keys off while they run
  // (it cannot change inside a transaction), each checked with foreign_key_check before it
  // commits, and on again after.
  SEEKD_RETURN_IF_ERROR(Exec("PRAGMA foreign_keys=OFF"));
  Status migrated = ApplyMigrations(migrations, current);
  SEEKD_RETURN_IF_ERROR(Exec("PRAGMA foreign_keys=ON"));
  return migrated;
}

Status Database::ApplyMigrations(const std::vector<Migration>& migrations, int current) {
  for (const auto& m : migrations) {
    if (m.version <= current) continue;
    Transaction tx(*this);
    SEEKD_RETURN_IF_ERROR(tx.begin_status());
    if (Status s = Exec(m.sql); !s.ok()) {
      return Status::Internal("migration " + std::to_string(m.version) + " (" + m.name +
                              ") failed: " + s.message());
    }
    auto violations = Prepare("PRAGMA foreign_key_check");
    if (!violations.ok()) return violations.status();
    auto row = violations->Step();
    if (!row.ok()) return row.status();
    if (*row) {
      return Status::Internal("migration " + std::to_string(m.version) + " (" + m.name +
                              ") breaks a foreign key in table " + violations->ColumnText(0));
    }
    auto st = Prepare(
        "INSERT INTO schema_migrations(version, name, applied_at) "
        "VALUES (?, ?, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))");
    if (!st.ok()) return st.status();
    st->Bind(1, static_cast<std::int64_t>(m.version)).Bind(2, m.name);
    SEEKD_RETURN_IF_ERROR(st->Run());
    SEEKD_RETURN_IF_ERROR(tx.Commit());
    spdlog::info("storage: applied migration {:04d} {}", m.version, m.name);
  }
  return Status::Ok();
}

}  // namespace seekd::storage
