#pragma once
// RAII wrappers over SQLite: connections, prepared statements, transactions and read scopes.
// One writer connection, used under its mutex by a Transaction; a few reader connections (WAL
// lets them run beside the writer), each held by one ReadScope at a time. Statements are
// prepared on the connection the calling thread holds on that database.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/status.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace seekd::storage {

class Database;
class ReadScope;
namespace internal {
class MapCache;
}

// A prepared statement. Parameters are bound, never spliced into SQL. Indices start at 1.
class Statement {
 public:
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  ~Statement();

  Statement& Bind(int index, std::int64_t value);
  Statement& Bind(int index, double value);
  Statement& Bind(int index, std::string_view text);
  Statement& BindBlob(int index, std::string_view bytes);
  Statement& BindNull(int index);

  // Steps once: true when a row is available, false when done; a failed Status on error.
  [[nodiscard]] Result<bool> Step();
  // Steps to completion, expecting no rows.
  [[nodiscard]] Status Run();

  std::int64_t ColumnInt(int index) const;
  double ColumnDouble(int index) const;
  std::string ColumnText(int index) const;
  std::string ColumnBlob(int index) const;
  bool ColumnIsNull(int index) const;

 private:
  friend class Database;
  class ReadScope;
  Statement(sqlite3* db, sqlite3_stmt* stmt, bool* in_use = nullptr)
      : db_(db), stmt_(stmt), in_use_(in_use) {}
  sqlite3* db_;
  sqlite3_stmt* stmt_;
  bool* in_use_;  // a cached statement's flag: reset and handed back, not finalized
  Status bind_error_;
};

// A write transaction (BEGIN IMMEDIATE) on the writer connection. Holds its lock; rolls back in
// its destructor unless committed, and never throws from it.
class Transaction {
 public:
  explicit Transaction(Database& db);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();

  // The status of BEGIN; check it before using the transaction.
  const Status& begin_status() const { return begin_status_; }
  [[nodiscard]] Status Commit();

 private:
  Database& db_;
  std::unique_lock<std::recursive_mutex> lock_;
  Status begin_status_;
  bool done_ = false;
};

struct Migration {
  int version;
  std::string name;
  std::string sql;
};

class Database {
 public:
  // Opens (creating if needed) the file, sets WAL, synchronous=FULL, foreign keys on and a busy
  // timeout, then applies the migrations not yet recorded, each in its own transaction with its
  // version row. UNAVAILABLE when the file cannot be opened; INTERNAL when a migration fails.
  // `max_bytes` > 0 caps the database's size (PRAGMA max_page_count): a write that would pass
  // it fails as one on a full disk does. Any write failing for want of space is
  // RESOURCE_EXHAUSTED "disk full: ..."; one to a read-only file is FAILED_PRECONDITION.
  [[nodiscard]] static Result<std::unique_ptr<Database>> Open(
      const std::filesystem::path& path, const std::vector<Migration>& migrations,
      std::int64_t max_bytes = 0);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // On the connection this thread holds (a Transaction's or a ReadScope's); INTERNAL outside
  // both. Statements are prepared once per connection and SQL text and kept (reset between
  // uses); a statement whose text is in use already is prepared afresh.
  [[nodiscard]] Result<Statement> Prepare(std::string_view sql);
  [[nodiscard]] Status Exec(std::string_view sql);
  std::int64_t LastInsertId() const;
  int Changes() const;

  // A ReadScope for the caller's reads.
  [[nodiscard]] ReadScope Read();

  // Counts the transactions that changed the maps or locations tables, bumped once each has
  // committed or rolled back: what was read of them at one count is still true while it stands.
  std::uint64_t MapsVersion() const { return maps_version_.load(std::memory_order_acquire); }
  // True while the calling thread holds a transaction or a read scope on this database: a read
  // then may see uncommitted writes or an older snapshot, so it is not one to cache.
  bool Holding() const { return Current() != nullptr; }
  internal::MapCache& map_cache() { return *map_cache_; }  // MapRepository's

  // Versions recorded in schema_migrations, ascending.
  [[nodiscard]] Result<std::vector<int>> AppliedMigrations();
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Connection;
  Database(std::unique_ptr<Connection> writer, std::filesystem::path path);
  Status Migrate(const std::vector<Migration>& migrations);
  Status ApplyMigrations(const std::vector<Migration>& migrations, int current);
  Status CapSize(std::int64_t max_bytes);
  Connection* Current() const;
  Result<Connection*> Held() const;  // Current(), or INTERNAL outside a transaction or scope
  Connection* AcquireReader();       // null when none can be opened
  void ReleaseReader(Connection* reader);
  static void OnWrite(void* self, int op, const char* schema, const char* table, long long row);
  void EndWrite();  // after a transaction's end: counts it when it touched the maps

  friend class Statement;
  friend class Transaction;
  friend class ReadScope;
  std::unique_ptr<Connection> writer_;
  std::filesystem::path path_;
  bool has_readers_;            // under readers_mutex_
  std::recursive_mutex mutex_;  // the writer's
  std::mutex readers_mutex_;
  std::condition_variable reader_free_;
  std::vector<std::unique_ptr<Connection>> readers_;  // opened on first need, up to kReaders
  std::vector<Connection*> idle_readers_;
  bool maps_touched_ = false;  // under mutex_: the open transaction changed maps or locations
  std::atomic<std::uint64_t> maps_version_{0};
  std::unique_ptr<internal::MapCache> map_cache_;
};

// A consistent read: one reader connection in one read transaction (a snapshot of what was
// committed when it began) for the scope's life. Nested in a Transaction or another ReadScope
// of the same thread, it uses that one's connection (and sees its uncommitted writes). A
// database in memory has no readers: the scope takes the writer's lock instead.
class ReadScope {
 public:
  explicit ReadScope(Database& db);
  ReadScope(const ReadScope&) = delete;
  ReadScope& operator=(const ReadScope&) = delete;
  ~ReadScope();

 private:
  Database& db_;
  std::unique_lock<std::recursive_mutex> lock_;
  Database::Connection* reader_ = nullptr;  // the pooled connection held, if any
  bool pushed_ = false;
};

}  // namespace seekd::storage
