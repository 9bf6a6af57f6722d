#include "rows.hpp"

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/time_util.h>

#include <nlohmann/json.hpp>

namespace seekd::exporter {

EventRow ToRow(const v1::Search& search, const v1::SearchEvent& event) {
  EventRow row;
  row.search_id = search.id();
  row.sequence = event.sequence();
  row.kind = v1::SearchEvent::Kind_Name(event.kind());
  row.robot = search.robot_id();
  row.map = search.map_id();
  row.targets =
      nlohmann::json(std::vector<std::string>(search.targets().begin(), search.targets().end()))
          .dump();
  if (event.state() != v1::SEARCH_STATE_UNSPECIFIED)
    row.state = v1::SearchState_Name(event.state());
  row.elapsed_s = event.elapsed_s();
  row.location = event.location_name();
  row.message = event.message();
  row.stored_at = google::protobuf::util::TimeUtil::ToString(event.time());
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(event, &row.event, options);
  return row;
}

}  // namespace seekd::exporter
