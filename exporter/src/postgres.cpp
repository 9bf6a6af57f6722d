#include "postgres.hpp"

#include <fmt/format.h>

#include <pqxx/pqxx>
#include <regex>

namespace seekd::exporter {

const char* const kSchema = R"sql(
CREATE TABLE IF NOT EXISTS seekd_events (
  home        text             NOT NULL,  -- seekd-export --home
  search_id   text             NOT NULL,
  sequence    bigint           NOT NULL,  -- 1, 2, ... within the search
  kind        text             NOT NULL,  -- PLAN_MADE, DETECTION, RECOVERY, FINISHED, ...
  robot       text             NOT NULL,
  map         text             NOT NULL,
  targets     jsonb            NOT NULL,  -- the search's targets, ["glasses", "keys"]
  state       text             NOT NULL,  -- STATE_CHANGED and FINISHED: the state, else ''
  elapsed_s   double precision NOT NULL,  -- robot time since the search started
  location    text             NOT NULL,  -- the location's name, '' when none
  message     text             NOT NULL,
  stored_at   timestamptz      NOT NULL,  -- when seekd stored the event
  event       jsonb            NOT NULL,  -- the whole SearchEvent (proto3 JSON, proto names)
  PRIMARY KEY (home, search_id, sequence)
);
CREATE INDEX IF NOT EXISTS seekd_events_by_kind ON seekd_events (kind, stored_at);
)sql";

namespace {

constexpr const char* kInsertColumns =
    "INSERT INTO seekd_events (home, search_id, sequence, kind, robot, map, targets, state, "
    "elapsed_s, location, message, stored_at, event)";

std::string Explained(const char* doing, const pqxx::broken_connection& e) {
  const std::string what = e.what();
  if (what.find("password authentication failed") != std::string::npos ||
      what.find("no pg_hba.conf entry") != std::string::npos ||
      what.find("role \"") != std::string::npos) {
    return fmt::format(
        "PostgreSQL refused the login while {}: {} (check the user and password "
        "in --postgres, PGPASSWORD or ~/.pgpass)",
        doing, what);
  }
  if (what.find("database \"") != std::string::npos) {
    return fmt::format("PostgreSQL has no such database while {}: {}", doing, what);
  }
  return fmt::format(
      "cannot reach PostgreSQL while {}: {} (is it running, and is --postgres "
      "its address?)",
      doing, what);
}

}  // namespace

std::string Redacted(const std::string& conninfo) {
  static const std::regex kKeyword(R"((password\s*=\s*)('(\\.|[^'])*'|\S+))");
  static const std::regex kUri(R"((postgres(ql)?://[^:/@\s]*):[^@\s]*@)");
  return std::regex_replace(std::regex_replace(conninfo, kKeyword, "$1***"), kUri, "$1:***@");
}

Postgres::Postgres(std::string conninfo, std::string home)
    : conninfo_(std::move(conninfo)), home_(std::move(home)) {}

Postgres::~Postgres() = default;

pqxx::connection& Postgres::Connection() {
  if (!connection_ || !connection_->is_open()) {
    connection_.reset();
    connection_ = std::make_unique<pqxx::connection>(conninfo_);
  }
  return *connection_;
}

// Runs f, turning libpq's failures into what an operator can act on. A broken connection is
// dropped so that the next call connects again.
template <typename F>
auto Postgres::Guarded(const char* doing, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const pqxx::broken_connection& e) {
    connection_.reset();
    throw ExportError(Explained(doing, e));
  } catch (const pqxx::undefined_table& e) {
    throw ExportError(
        fmt::format("the database has no table seekd_events ({}): make it with `seekd-export "
                    "--create-schema` (docs/operations.md shows the SQL)",
                    Describe()));
  } catch (const pqxx::disk_full& e) {
    connection_.reset();
    throw ExportError(
        fmt::format("PostgreSQL's disk is full while {}: {} (the events wait in "
                    "seekd and are written once there is space)",
                    doing, e.what()));
  } catch (const pqxx::failure& e) {
    connection_.reset();
    throw ExportError(fmt::format("PostgreSQL failed while {}: {}", doing, e.what()));
  }
}

std::string Postgres::Describe() {
  if (!connection_ || !connection_->is_open()) return "PostgreSQL at '" + Redacted(conninfo_) + "'";
  const char* host = connection_->hostname();
  return fmt::format("database {} on {}:{} as {}", connection_->dbname(),
                     host && *host ? host : "local socket", connection_->port(),
                     connection_->username());
}

void Postgres::CreateSchema() {
  Guarded("creating the table", [&] {
    pqxx::work tx(Connection());
    tx.exec(kSchema);
    tx.commit();
  });
}

std::map<std::string, Stored> Postgres::StoredSearches() {
  return Guarded("reading what is already exported", [&] {
    pqxx::read_transaction tx(Connection());
    const auto result = tx.exec_params(
        "SELECT search_id, max(sequence), bool_or(kind = 'FINISHED') FROM seekd_events "
        "WHERE home = $1 GROUP BY search_id",
        home_);
    std::map<std::string, Stored> out;
    for (const auto& r : result) {
      out[r[0].as<std::string>()] = {r[1].as<std::int64_t>(), r[2].as<bool>()};
    }
    return out;
  });
}

// One INSERT for the whole batch (one round trip, not one per row), every value quoted by
// libpq's own escaping.
void Postgres::Write(const std::vector<EventRow>& rows) {
  if (rows.empty()) return;
  Guarded("writing events", [&] {
    pqxx::work tx(Connection());
    std::string sql = std::string(kInsertColumns) + " VALUES ";
    for (const auto& r : rows) {
      if (&r != &rows.front()) sql += ", ";
      sql += fmt::format(
          "({}, {}, {}, {}, {}, {}, {}::jsonb, {}, {}, {}, {}, {}::timestamptz, "
          "{}::jsonb)",
          tx.quote(home_), tx.quote(r.search_id), r.sequence, tx.quote(r.kind), tx.quote(r.robot),
          tx.quote(r.map), tx.quote(r.targets), tx.quote(r.state), tx.quote(r.elapsed_s),
          tx.quote(r.location), tx.quote(r.message), tx.quote(r.stored_at), tx.quote(r.event));
    }
    sql += " ON CONFLICT (home, search_id, sequence) DO NOTHING";
    tx.exec0(sql);
    tx.commit();
  });
}

}  // namespace seekd::exporter
