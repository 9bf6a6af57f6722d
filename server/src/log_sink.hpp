#pragma once
// A search's events into the event log: seekd's events become the API's there, and a state
// change is stored with the row of the search it changes.

#include <string>

#include "seekd/search/event_sink.hpp"
#include "seekd/server/event_log.hpp"

namespace seekd::server {

class LogSink final : public search::EventSink {
 public:
  LogSink(EventLog& log, std::string search_id) : log_(log), id_(std::move(search_id)) {}
  void Post(SearchEvent event) override;
  [[nodiscard]] Status Flush() override;
  [[nodiscard]] Status Record(SearchEvent event, search::StateChange change) override;
  void Halt(Status why) override;
  void ClearHalt() override;

 private:
  EventLog& log_;
  std::string id_;
};

}  // namespace seekd::server
