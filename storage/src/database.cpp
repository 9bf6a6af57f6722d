#include "seekd/storage/database.hpp"

#include <spdlog/spdlog.h>
#include <sqlite3.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <vector>

#include "map_cache.hpp"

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

struct Held {
  const Database* db;
  void* connection;
};
// The connections this thread holds, innermost last: scopes nest strictly (RAII).
thread_local std::vector<Held> held;

bool InMemory(const std::filesystem::path& path) {
  const std::string text = path.string();
  return text.empty() || text == ":memory:" || text.starts_with("file::memory:");
}

sqlite3* OpenHandle(const std::filesystem::path& path, int flags, Status* error) {
  sqlite3* handle = nullptr;
  if (sqlite3_open_v2(path.c_str(), &handle, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    std::string message = handle ? sqlite3_errmsg(handle) : "out of memory";
    sqlite3_close(handle);
    *error = Status::Unavailable("cannot open database '" + path.string() + "': " + message);
    return nullptr;
  }
  sqlite3_busy_timeout(handle, 5000);
  return handle;
}

constexpr std::size_t kReaders = 4;  // beyond the cores' count, readers would only queue

}  // namespace

// One SQLite handle with its prepared statements; used by one thread at a time.
struct Database::Connection {
  struct Cached {
    sqlite3_stmt* stmt = nullptr;
    bool in_use = false;
  };
  explicit Connection(sqlite3* h) : handle(h) {}
  ~Connection() {
    for (auto& [sql, cached] : statements) sqlite3_finalize(cached.stmt);
    sqlite3_close_v2(handle);
  }
  Result<Statement> Prepare(std::string_view sql);
  Status Exec(std::string_view sql);

  sqlite3* handle;
  std::map<std::string, Cached, std::less<>> statements;
};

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
    SEEKD_ASSIGN_OR_RETURN(auto row, Step());
    if (!row) return Status::Ok();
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
  held.push_back({&db_, db_.writer_.get()});
  begin_status_ = db_.writer_->Exec("BEGIN IMMEDIATE");
  done_ = !begin_status_.ok();
}

Transaction::~Transaction() {
  sqlite3* handle = db_.writer_->handle;
  // SQLite ends a transaction itself on some errors (SQLITE_FULL among them).
  if (!done_ && sqlite3_get_autocommit(handle) == 0) {
    if (sqlite3_exec(handle, "ROLLBACK", nullptr, nullptr, nullptr) != SQLITE_OK) {
      SPDLOG_ERROR("storage: rollback failed: {}", sqlite3_errmsg(handle));
    }
  }
  db_.EndWrite();
  held.pop_back();
}

Status Transaction::Commit() {
  if (done_) return Status::Internal("transaction already finished");
  Status s = db_.writer_->Exec("COMMIT");
  if (s.ok()) done_ = true;
  db_.EndWrite();
  return s;
}

ReadScope::ReadScope(Database& db) : db_(db) {
  if (db_.Current() != nullptr) return;  // nested: the outer scope's connection serves
  reader_ = db_.AcquireReader();
  if (reader_ == nullptr) {
    lock_ = std::unique_lock(db_.mutex_);
    held.push_back({&db_, db_.writer_.get()});
    pushed_ = true;
    return;
  }
  held.push_back({&db_, reader_});
  pushed_ = true;
  if (Status s = reader_->Exec("BEGIN"); !s.ok()) {
    SPDLOG_WARN("storage: a read transaction did not begin: {}", s.message());
  }
}

ReadScope::~ReadScope() {
  if (!pushed_) return;
  held.pop_back();
  if (reader_ == nullptr) return;
  if (sqlite3_get_autocommit(reader_->handle) == 0) {
    sqlite3_exec(reader_->handle, "COMMIT", nullptr, nullptr, nullptr);
  }
  db_.ReleaseReader(reader_);
}

Result<std::unique_ptr<Database>> Database::Open(const std::filesystem::path& path,
                                                 const std::vector<Migration>& migrations,
                                                 std::int64_t max_bytes) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  Status error;
  sqlite3* handle = OpenHandle(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, &error);
  if (handle == nullptr) return error;
  std::unique_ptr<Database> db(new Database(std::make_unique<Connection>(handle), path));
  for (const char* pragma :
       {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL", "PRAGMA foreign_keys=ON",
        // Checkpoints every 1000 pages (SQLite's default), and the WAL file is cut back to
        // 16 MB after each, so sustained writes do not leave it growing.
        "PRAGMA wal_autocheckpoint=1000", "PRAGMA journal_size_limit=16777216"}) {
    auto st = db->writer_->Prepare(pragma);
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

Database::Database(std::unique_ptr<Connection> writer, std::filesystem::path path)
    : writer_(std::move(writer)),
      path_(std::move(path)),
      has_readers_(!InMemory(path_)),
      map_cache_(std::make_unique<internal::MapCache>()) {
  sqlite3_update_hook(writer_->handle, &Database::OnWrite, this);
}

// SQLite calls this on the writer's thread for each row a statement inserts, updates or
// deletes, before the transaction ends.
void Database::OnWrite(void* self, int, const char*, const char* table, long long) {
  if (std::strcmp(table, "maps") == 0 || std::strcmp(table, "locations") == 0) {
    static_cast<Database*>(self)->maps_touched_ = true;
  }
}

void Database::EndWrite() {
  if (!maps_touched_) return;
  maps_touched_ = false;
  maps_version_.fetch_add(1, std::memory_order_acq_rel);
}

Status Database::CapSize(std::int64_t max_bytes) {
  SEEKD_ASSIGN_OR_RETURN(auto page_size, writer_->Prepare("PRAGMA page_size"));
  auto row = page_size.Step();
  if (!row.ok()) return row.status();
  const std::int64_t pages = std::max<std::int64_t>(1, max_bytes / page_size.ColumnInt(0));
  // SQLite keeps the cap at or above the current size: a database over it cannot grow at all.
  SEEKD_ASSIGN_OR_RETURN(auto cap,
                         writer_->Prepare("PRAGMA max_page_count = " + std::to_string(pages)));
  row = cap.Step();
  if (!row.ok()) return row.status();
  SPDLOG_INFO("storage: database size capped at {} pages ({} bytes)", cap.ColumnInt(0),
              cap.ColumnInt(0) * page_size.ColumnInt(0));
  return Status::Ok();
}

Database::~Database() = default;

ReadScope Database::Read() { return ReadScope(*this); }

Database::Connection* Database::Current() const {
  for (auto it = held.rbegin(); it != held.rend(); ++it) {
    if (it->db == this) return static_cast<Connection*>(it->connection);
  }
  return nullptr;
}

Database::Connection* Database::AcquireReader() {
  std::unique_lock lock(readers_mutex_);
  if (!has_readers_) return nullptr;
  while (idle_readers_.empty()) {
    if (readers_.size() < kReaders) {
      Status error;
      sqlite3* handle = OpenHandle(path_, SQLITE_OPEN_READONLY, &error);
      if (handle == nullptr) {
        SPDLOG_WARN("storage: no reader connection, reads share the writer: {}", error.message());
        has_readers_ = false;
        return nullptr;
      }
      readers_.push_back(std::make_unique<Connection>(handle));
      return readers_.back().get();
    }
    reader_free_.wait(lock);
  }
  Connection* reader = idle_readers_.back();
  idle_readers_.pop_back();
  return reader;
}

void Database::ReleaseReader(Connection* reader) {
  {
    std::lock_guard lock(readers_mutex_);
    idle_readers_.push_back(reader);
  }
  reader_free_.notify_one();
}

Result<Database::Connection*> Database::Held() const {
  Connection* connection = Current();
  if (connection == nullptr) {
    return Status::Internal("storage: a statement outside a transaction or a read scope");
  }
  return connection;
}

Result<Statement> Database::Prepare(std::string_view sql) {
  SEEKD_ASSIGN_OR_RETURN(auto connection, Held());
  return (connection)->Prepare(sql);
}

Status Database::Exec(std::string_view sql) {
  SEEKD_ASSIGN_OR_RETURN(auto connection, Held());
  return (connection)->Exec(sql);
}

std::int64_t Database::LastInsertId() const {
  const Connection* connection = Current();
  return sqlite3_last_insert_rowid((connection ? connection : writer_.get())->handle);
}

int Database::Changes() const {
  const Connection* connection = Current();
  return sqlite3_changes((connection ? connection : writer_.get())->handle);
}

Result<Statement> Database::Connection::Prepare(std::string_view sql) {
  auto it = statements.find(sql);
  if (it != statements.end() && !it->second.in_use) {
    it->second.in_use = true;
    return Statement(handle, it->second.stmt, &it->second.in_use);
  }
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(handle, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr) !=
      SQLITE_OK) {
    return Status::Internal(std::string("cannot prepare SQL: ") + sqlite3_errmsg(handle));
  }
  constexpr std::size_t kMaxCached = 256;  // SQL texts built with values are not worth keeping
  if (it == statements.end() && stmt != nullptr && statements.size() < kMaxCached) {
    Cached& cached = statements[std::string(sql)];
    cached = {stmt, true};
    return Statement(handle, stmt, &cached.in_use);
  }
  return Statement(handle, stmt);
}

Status Database::Connection::Exec(std::string_view sql) {
  const std::string text(sql);
  char* error = nullptr;
  if (sqlite3_exec(handle, text.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    Status s = SqliteError(handle, "SQL");
    sqlite3_free(error);
    return s;
  }
  return Status::Ok();
}

Result<std::vector<int>> Database::AppliedMigrations() {
  auto read = Read();
  SEEKD_ASSIGN_OR_RETURN(auto st,
                         Prepare("SELECT version FROM schema_migrations ORDER BY version"));
  std::vector<int> versions;
  while (true) {
    SEEKD_ASSIGN_OR_RETURN(auto row, st.Step());
    if (!row) break;
    versions.push_back(static_cast<int>(st.ColumnInt(0)));
  }
  return versions;
}

Status Database::Migrate(const std::vector<Migration>& migrations) {
  SEEKD_RETURN_IF_ERROR(
      writer_->Exec("CREATE TABLE IF NOT EXISTS schema_migrations ("
                    " version INTEGER PRIMARY KEY, name TEXT NOT NULL, applied_at TEXT NOT NULL)"));
  SEEKD_ASSIGN_OR_RETURN(auto applied, AppliedMigrations());
  const int current = applied.empty() ? 0 : applied.back();
  // As SQLite prescribes for migrations that rebuild a table: foreign keys off while they run
  // (it cannot change inside a transaction), each checked with foreign_key_check before it
  // commits, and on again after.
  SEEKD_RETURN_IF_ERROR(writer_->Exec("PRAGMA foreign_keys=OFF"));
  Status migrated = ApplyMigrations(migrations, current);
  SEEKD_RETURN_IF_ERROR(writer_->Exec("PRAGMA foreign_keys=ON"));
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
    SEEKD_ASSIGN_OR_RETURN(auto violations, Prepare("PRAGMA foreign_key_check"));
    SEEKD_ASSIGN_OR_RETURN(auto row, violations.Step());
    if (row) {
      return Status::Internal("migration " + std::to_string(m.version) + " (" + m.name +
                              ") breaks a foreign key in table " + violations.ColumnText(0));
    }
    SEEKD_ASSIGN_OR_RETURN(auto st,
                           Prepare("INSERT INTO schema_migrations(version, name, applied_at) "
                                   "VALUES (?, ?, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))"));
    st.Bind(1, static_cast<std::int64_t>(m.version)).Bind(2, m.name);
    SEEKD_RETURN_IF_ERROR(st.Run());
    SEEKD_RETURN_IF_ERROR(tx.Commit());
    SPDLOG_INFO("storage: applied migration {:04d} {}", m.version, m.name);
  }
  return Status::Ok();
}

}  // namespace seekd::storage
