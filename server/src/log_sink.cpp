#include "log_sink.hpp"

#include <nlohmann/json.hpp>

#include "stored_event.hpp"

namespace seekd::server {
namespace {

// The unsearched list as the search row keeps it.
std::string UnsearchedJson(const std::vector<EventUnsearched>& unsearched) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& u : unsearched) {
    out.push_back({{"location_id", u.location_id},
                   {"location_name", u.location_name},
                   {"reason", u.reason},
                   {"attempts", u.attempts}});
  }
  return out.dump();
}

}  // namespace

void LogSink::Post(SearchEvent event) { log_.Post(id_, ToApi(event)); }

Status LogSink::Flush() { return log_.Flush(id_); }

Status LogSink::Record(SearchEvent event, search::StateChange change) {
  const std::string unsearched = UnsearchedJson(event.unsearched);
  return log_
      .AppendWithState(id_, ToApi(event), change.state, change.found, change.message, unsearched,
                       std::move(change.memory))
      .status();
}

void LogSink::Halt(Status why) { log_.Halt(id_, std::move(why)); }

void LogSink::ClearHalt() { log_.ClearHalt(id_); }

}  // namespace seekd::server
