#pragma once
// The exporter's side of PostgreSQL: the seekd_events table, what of each search it already
// holds, and writing rows so that writing the same row twice keeps one.

#include <cstdint>
#include <map>
#include <memory>
#include <pqxx/connection>
#include <stdexcept>
#include <string>
#include <vector>

#include "rows.hpp"

namespace seekd::exporter {

// The table (and its index) that `seekd-export --create-schema` makes.
extern const char* const kSchema;

// A failure that says what is wrong and what to do, e.g. "PostgreSQL refused the login ...".
class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A connection string fit for a log line: its password (keyword or URI form) as "***".
std::string Redacted(const std::string& conninfo);

// What the table holds of one search.
struct Stored {
  std::int64_t last_sequence = 0;
  bool finished = false;  // its FINISHED event is stored
};

class Postgres {
 public:
  // `conninfo`: a libpq connection string or URI ("host=... dbname=..." or "postgresql://...").
  Postgres(std::string conninfo, std::string home);
  ~Postgres();

  // Each throws ExportError; a broken connection is made again by the next call.
  void CreateSchema();
  std::map<std::string, Stored> StoredSearches();  // this home's searches
  void Write(const std::vector<EventRow>& rows);   // one transaction
  std::string Describe();                          // "database seekd on 127.0.0.1:5432 as seekd"

 private:
  pqxx::connection& Connection();
  template <typename F>
  auto Guarded(const char* doing, F&& f) -> decltype(f());

  std::string conninfo_, home_;
  std::unique_ptr<pqxx::connection> connection_;
};

}  // namespace seekd::exporter
