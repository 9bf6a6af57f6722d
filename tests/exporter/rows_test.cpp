#include "rows.hpp"

#include <google/protobuf/util/time_util.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "postgres.hpp"

namespace seekd::exporter {
namespace {

TEST(RowsTest, AnEventBecomesItsColumnsAndItsWholeSelfAsJson) {
  v1::Search search;
  search.set_id("search-4");
  search.set_robot_id("sim-1");
  search.set_map_id("map-1");
  search.add_targets("glasses");
  search.add_targets("keys");
  v1::SearchEvent event;
  event.set_sequence(7);
  event.set_kind(v1::SearchEvent::DETECTION);
  event.set_elapsed_s(81.5);
  event.set_location_name("side table");
  event.set_message("saw the \"glasses\"");
  auto* d = event.add_detections();
  d->set_object("glasses");
  d->set_accepted(true);
  *event.mutable_time() = google::protobuf::util::TimeUtil::MillisecondsToTimestamp(1766518800123);

  const EventRow row = ToRow(search, event);
  EXPECT_EQ(row.search_id, "search-4");
  EXPECT_EQ(row.sequence, 7);
  EXPECT_EQ(row.kind, "DETECTION");
  EXPECT_EQ(row.robot, "sim-1");
  EXPECT_EQ(row.map, "map-1");
  EXPECT_EQ(nlohmann::json::parse(row.targets), nlohmann::json({"glasses", "keys"}));
  EXPECT_EQ(row.state, "");  // only STATE_CHANGED and FINISHED carry one
  EXPECT_EQ(row.elapsed_s, 81.5);
  EXPECT_EQ(row.location, "side table");
  EXPECT_EQ(row.stored_at, "2025-12-23T19:40:00.123Z");
  const auto json = nlohmann::json::parse(row.event);
  EXPECT_EQ(json["location_name"], "side table");  // the proto's names, for SQL
  EXPECT_EQ(json["detections"][0]["accepted"], true);
  EXPECT_EQ(json["kind"], "DETECTION");

  event.set_kind(v1::SearchEvent::FINISHED);
  event.set_state(v1::INCOMPLETE);
  EXPECT_EQ(ToRow(search, event).state, "INCOMPLETE");
}

TEST(RowsTest, ALoggedConnectionStringHasNoPassword) {
  EXPECT_EQ(Redacted("host=db user=seekd password=s3cret dbname=fleet"),
            "host=db user=seekd password=*** dbname=fleet");
  EXPECT_EQ(Redacted("host=db password = 'two words' port=5"), "host=db password = *** port=5");
  EXPECT_EQ(Redacted("postgresql://seekd:s3cret@db.example:5432/fleet"),
            "postgresql://seekd:***@db.example:5432/fleet");
  EXPECT_EQ(Redacted("host=db user=seekd"), "host=db user=seekd");
}

}  // namespace
}  // namespace seekd::exporter
