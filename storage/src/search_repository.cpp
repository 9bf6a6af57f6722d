#include "seekd/storage/search_repository.hpp"

#include <nlohmann/json.hpp>

#include "internal.hpp"
#include "seekd/storage/event_payload.hpp"

namespace seekd::storage {
namespace {

using internal::ForEachRow;

constexpr const char* kColumns =
    "s.id, s.map_id, s.robot_id, s.targets, s.strategy, s.cost_function, s.request, s.state, "
    "s.found, s.message, s.created_at, COALESCE(s.finished_at, ''), "
    "(SELECT COALESCE(MAX(e.sequence), 0) FROM search_events e WHERE e.search_id = s.id), "
    "s.unsearched, s.started_by, s.cancelled_by";

std::vector<std::string> StringsFromJson(const std::string& text) {
  std::vector<std::string> out;
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_array()) {
    for (const auto& v : j) {
      if (v.is_string()) out.push_back(v.get<std::string>());
    }
  }
  return out;
}

SearchRecord Read(const Statement& st) {
  SearchRecord r;
  r.id = FormatId("search", st.ColumnInt(0));
  r.map_id = FormatId("map", st.ColumnInt(1));
  r.robot_id = st.ColumnText(2);
  r.targets = StringsFromJson(st.ColumnText(3));
  r.strategy = st.ColumnText(4);
  r.cost_function = st.ColumnText(5);
  r.request_json = st.ColumnText(6);
  r.state = ParseSearchState(st.ColumnText(7)).value_or(SearchState::kFailed);
  r.found = StringsFromJson(st.ColumnText(8));
  r.message = st.ColumnText(9);
  r.created_at = st.ColumnText(10);
  r.finished_at = st.ColumnText(11);
  r.last_sequence = st.ColumnInt(12);
  r.unsearched_json = st.ColumnText(13);
  r.started_by = st.ColumnText(14);
  r.cancelled_by = st.ColumnText(15);
  return r;
}

Result<std::int64_t> Resolve(std::string_view id) {
  const auto row = ParseId("search", id);
  if (!row) return Status::NotFound("no search " + Quoted(id));
  return *row;
}

Result<SearchRecord> GetByRow(Database& db, std::int64_t row) {
  return internal::GetRow(db, std::string("SELECT ") + kColumns + " FROM searches s WHERE s.id = ?",
                          row, "search", "search", Read);
}

Result<std::int64_t> Append(Database& db, std::int64_t row, const std::string& kind,
                            const std::string& payload) {
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db.Prepare(
          "INSERT INTO search_events(search_id, sequence, kind, payload, created_at) VALUES (?1, "
          "(SELECT COALESCE(MAX(sequence), 0) + 1 FROM search_events WHERE search_id = ?1), ?2, "
          "?3, "
          "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')) RETURNING sequence"));
  st.Bind(1, row).Bind(2, kind).Bind(3, payload);
  SEEKD_ASSIGN_OR_RETURN(auto stored, st.Step());
  if (!stored) return Status::Internal("the event's insert returned no sequence");
  const std::int64_t seq = st.ColumnInt(0);
  SEEKD_RETURN_IF_ERROR(st.Run());  // steps past the RETURNING row, which completes the insert
  return seq;
}

}  // namespace

Result<SearchRecord> SearchRepository::Create(const NewSearch& search) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto map_row, internal::ResolveMap(db_, search.map_id));
  SEEKD_ASSIGN_OR_RETURN(auto st,
                         db_.Prepare("INSERT INTO searches(map_id, robot_id, targets, strategy, "
                                     "cost_function, request, state, "
                                     "created_at, started_by) VALUES (?, ?, ?, ?, ?, ?, 'PENDING', "
                                     "strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), ?)"));
  st.Bind(1, map_row)
      .Bind(2, search.robot_id)
      .Bind(3, nlohmann::json(search.targets).dump())
      .Bind(4, search.strategy)
      .Bind(5, search.cost_function)
      .Bind(6, search.request_json)
      .Bind(7, search.started_by);
  SEEKD_RETURN_IF_ERROR(st.Run());
  SEEKD_ASSIGN_OR_RETURN(auto record, GetByRow(db_, db_.LastInsertId()));
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return record;
}

Status SearchRepository::SetCancelledBy(std::string_view id, std::string_view caller) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto row, Resolve(id));
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db_.Prepare("UPDATE searches SET cancelled_by = ? WHERE id = ? AND cancelled_by = ''"));
  st.Bind(1, caller).Bind(2, row);
  SEEKD_RETURN_IF_ERROR(st.Run());
  return tx.Commit();
}

Result<SearchRecord> SearchRepository::Get(std::string_view id) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto row, Resolve(id));
  return GetByRow(db_, row);
}

Result<Page<SearchRecord>> SearchRepository::List(std::optional<SearchState> state,
                                                  const PageRequest& page) {
  auto read = db_.Read();
  auto st =
      db_.Prepare(std::string("SELECT ") + kColumns +
                  " FROM searches s WHERE (?1 = '' OR s.state = ?1) AND (?2 = 0 OR s.id < ?2) "
                  "ORDER BY s.id DESC LIMIT ?3");
  if (!st.ok()) return st.status();
  st->Bind(1, state ? ToString(*state) : std::string_view())
      .Bind(2, page.after_row)
      .Bind(3, static_cast<std::int64_t>(page.limit) + 1);
  Page<SearchRecord> out;
  std::vector<std::int64_t> rows;
  SEEKD_RETURN_IF_ERROR(ForEachRow(*st, [&](const Statement& row) {
    rows.push_back(row.ColumnInt(0));
    out.items.push_back(Read(row));
  }));
  if (static_cast<int>(out.items.size()) > page.limit) {
    out.items.resize(page.limit);
    out.next_after_row = rows[page.limit - 1];
  }
  return out;
}

namespace {

Status UpdateRow(Database& db, std::int64_t row, SearchState state,
                 const std::vector<std::string>& found, const std::string& message,
                 const std::string& unsearched_json = "[]") {
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db.Prepare(
          "UPDATE searches SET state = ?, found = ?, message = ?, finished_at = CASE WHEN ? THEN "
          "strftime('%Y-%m-%dT%H:%M:%fZ', 'now') ELSE finished_at END, unsearched = ? WHERE id = "
          "?"));
  st.Bind(1, ToString(state))
      .Bind(2, nlohmann::json(found).dump())
      .Bind(3, message)
      .Bind(4, static_cast<std::int64_t>(IsFinal(state)))
      .Bind(5, unsearched_json)
      .Bind(6, row);
  SEEKD_RETURN_IF_ERROR(st.Run());
  if (db.Changes() == 0) return Status::NotFound("no search '" + FormatId("search", row) + "'");
  return Status::Ok();
}

}  // namespace

Status SearchRepository::Update(std::string_view id, SearchState state,
                                const std::vector<std::string>& found, const std::string& message) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto row, Resolve(id));
  SEEKD_RETURN_IF_ERROR(UpdateRow(db_, row, state, found, message));
  return tx.Commit();
}

Result<std::int64_t> SearchRepository::UpdateWithEvent(std::string_view id, SearchState state,
                                                       const std::vector<std::string>& found,
                                                       const std::string& message,
                                                       const std::string& kind,
                                                       const std::string& payload_json,
                                                       const std::string& unsearched_json) {
  std::vector<PendingEvent> one(1);
  one[0] = {std::string(id), kind, payload_json, state, found, message, unsearched_json, {}};
  AppendBatch(one);
  return one[0].sequence;
}

Result<std::int64_t> SearchRepository::AppendEvent(std::string_view id, const std::string& kind,
                                                   const std::string& payload_json) {
  std::vector<PendingEvent> one(1);
  one[0].search_id = std::string(id);
  one[0].kind = kind;
  one[0].payload_json = payload_json;
  AppendBatch(one);
  return one[0].sequence;
}

namespace {

Result<std::int64_t> StoreOne(Database& db, const PendingEvent& e) {
  SEEKD_ASSIGN_OR_RETURN(auto row, Resolve(e.search_id));
  if (e.state) {
    SEEKD_RETURN_IF_ERROR(UpdateRow(db, row, *e.state, e.found, e.message, e.unsearched_json));
  }
  SEEKD_RETURN_IF_ERROR(internal::RecordMemory(db, e.memory));
  return Append(db, row, e.kind, e.payload_json);
}

}  // namespace

namespace {

// Stores the batch in one transaction; with `isolate`, each event in a savepoint so that one
// that fails is undone alone. False when an event failed without `isolate` (nothing committed).
bool TryBatch(Database& db, std::vector<PendingEvent>& events, bool isolate) {
  Transaction tx(db);
  Status status = tx.begin_status();
  for (auto& e : events) {
    if (!status.ok()) break;
    if (isolate && !(status = db.Exec("SAVEPOINT event")).ok()) break;
    e.sequence = StoreOne(db, e);
    if (e.sequence.ok()) {
      if (isolate) status = db.Exec("RELEASE event");
    } else if (!isolate) {
      return false;
    } else if (!db.Exec("ROLLBACK TO event; RELEASE event").ok()) {
      // SQLite ended the whole transaction (a full disk does): the batch fails with the cause.
      status = e.sequence.status();
    }
  }
  if (status.ok()) status = tx.Commit();
  if (!status.ok()) {
    for (auto& e : events) e.sequence = status;
  }
  return true;
}

}  // namespace

void SearchRepository::AppendBatch(std::vector<PendingEvent>& events) {
  // Savepoints cost a statement each; they are needed only when an event fails.
  if (!TryBatch(db_, events, false)) TryBatch(db_, events, true);
}

Result<std::vector<SearchEventRecord>> SearchRepository::EventsAfter(std::string_view id,
                                                                     std::int64_t after,
                                                                     int limit) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto row, Resolve(id));
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db_.Prepare(
          "SELECT sequence, kind, payload, created_at FROM search_events WHERE search_id = ? AND "
          "sequence > ? ORDER BY sequence LIMIT ?"));
  st.Bind(1, row).Bind(2, after).Bind(3, static_cast<std::int64_t>(limit));
  std::vector<SearchEventRecord> out;
  SEEKD_RETURN_IF_ERROR(ForEachRow(st, [&](const Statement& r) {
    out.push_back({r.ColumnInt(0), r.ColumnText(1), r.ColumnText(2), r.ColumnText(3)});
  }));
  return out;
}

namespace {

constexpr const char* kStoppedMessage = "the server stopped while the search ran";

// The FINISHED event for a search the server left running: what its last stored event knew
// (robot time, pose, progress), the found list of its row, and the time now.
Result<std::string> InterruptedEvent(Database& db, std::int64_t row, const std::string& found) {
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db.Prepare(
          "SELECT (SELECT payload FROM search_events WHERE search_id = ?1 ORDER BY sequence DESC "
          "LIMIT 1), strftime('%Y-%m-%dT%H:%M:%fZ', 'now')"));
  st.Bind(1, row);
  if (auto r = st.Step(); !r.ok()) return r.status();
  SearchEvent event;
  if (auto last = DecodeEventPayload(st.ColumnText(0)); last.ok()) {
    event.elapsed_s = last->elapsed_s;
    event.robot_pose = last->robot_pose;
    event.locations_done = last->locations_done;
    event.locations_total = last->locations_total;
  }
  event.kind = EventKind::kFinished;
  event.state = SearchState::kInterrupted;
  event.message = kStoppedMessage;
  event.found = StringsFromJson(found);
  event.time = st.ColumnText(1);
  return EncodeEventPayload(event);
}

}  // namespace

Result<std::vector<std::string>> SearchRepository::InterruptUnfinished() {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db_.Prepare(
          "SELECT id, found FROM searches WHERE state IN ('PENDING', 'PLANNING', 'RUNNING')"));
  std::vector<std::pair<std::int64_t, std::string>> rows;
  SEEKD_RETURN_IF_ERROR(ForEachRow(
      st, [&](const Statement& r) { rows.emplace_back(r.ColumnInt(0), r.ColumnText(1)); }));
  std::vector<std::string> ids;
  for (const auto& [row, found] : rows) {
    SEEKD_ASSIGN_OR_RETURN(
        auto up, db_.Prepare("UPDATE searches SET state = 'INTERRUPTED', message = ?2, "
                             "finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?1"));
    up.Bind(1, row).Bind(2, std::string_view(kStoppedMessage));
    SEEKD_RETURN_IF_ERROR(up.Run());
    SEEKD_ASSIGN_OR_RETURN(auto event, InterruptedEvent(db_, row, found));
    SEEKD_RETURN_IF_ERROR(Append(db_, row, "FINISHED", event).status());
    ids.push_back(FormatId("search", row));
  }
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return ids;
}

Result<int> SearchRepository::CountForMap(std::string_view map_id) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto map_row, internal::ResolveMap(db_, map_id));
  return internal::Count(db_, "SELECT COUNT(*) FROM searches WHERE map_id = ?", map_row);
}

}  // namespace seekd::storage
