// Search events in seekd's own stored form: what version 1 is, byte for byte; its round trip;
// the refusals; and the migration that converts the API's JSON that earlier versions stored.
#include "seekd/storage/event_payload.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "seekd/storage/repositories.hpp"
#include "seekd/storage/search_repository.hpp"
#include "test_support.hpp"

namespace seekd::storage {
namespace {

using seekd::testing::ReadFile;
using seekd::testing::ReferenceData;
using seekd::testing::TempDir;

NewMap ArenaMap() {
  NewMap map;
  map.name = "arena";
  map.yaml_text = ReadFile(ReferenceData("arena.yaml"));
  map.image = ReadFile(ReferenceData("arena.pgm"));
  map.yaml = maps::ParseMapYaml(map.yaml_text).value();
  map.grid = maps::DecodeMapImage(map.yaml, map.image).value();
  return map;
}

SearchEvent FullPayload() {
  SearchEvent p;
  p.kind = EventKind::kFinished;
  p.elapsed_s = 185.225;
  p.robot_pose = Pose2D{1.5, -2.25, 0.125};
  p.location_id = "loc-3";
  p.location_name = "side \"table\"";
  EventDetection d;
  d.object = "keys";
  d.confidence = 0.875;
  d.position = Eigen::Vector2d(1.25, 2.5);
  d.accepted = true;
  d.photo_id = "photo-4";
  d.category = "mug";
  d.box = EventBox{10, 20, 30, 40};
  p.detections = {d, EventDetection{"glasses", 0.25, std::nullopt, false, "", "too weak", "", {}}};
  p.message = "every target found";
  p.state = SearchState::kIncomplete;
  p.locations_done = 4;
  p.locations_total = 5;
  p.found = {"keys"};
  p.order = {"bar", "bed"};
  p.time = "2026-12-21T17:00:00.125Z";
  p.unsearched = {{"loc-5", "bed", "viewpoint not reached", 2}};
  p.recovery_s = 12.5;
  return p;
}

TEST(EventPayloadTest, EveryFieldSurvivesTheRoundTripAndDefaultsAreLeftOut) {
  const SearchEvent p = FullPayload();
  auto back = DecodeEventPayload(EncodeEventPayload(p));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(*back, p);
  EXPECT_EQ(EncodeEventPayload(SearchEvent{}), R"({"v":1})");
  SearchEvent note;
  note.kind = EventKind::kNote;
  note.message = "obstruction ahead";
  EXPECT_EQ(EncodeEventPayload(note), R"({"kind":"NOTE","message":"obstruction ahead","v":1})");
}

// What version 1 means: this row, as stored, must read the same in every later seekd. A new
// form is a new version and a migration, never an edit of this text.
TEST(EventPayloadTest, AVersionOneRowReadsAsItWasWritten) {
  const std::string row =
      R"({"detections":[{"accepted":true,"box":{"height":40.0,"width":30.0,"x":10.0,"y":20.0},)"
      R"("category":"mug","confidence":0.875,"object":"keys","photo_id":"photo-4",)"
      R"("position":{"x":1.25,"y":2.5}},{"confidence":0.25,"object":"glasses",)"
      R"("reason":"too weak"}],"elapsed_s":185.225,"found":["keys"],)"
      R"("kind":"FINISHED","location_id":"loc-3","location_name":"side \"table\"",)"
      R"("locations_done":4,"locations_total":5,"message":"every target found",)"
      R"("order":["bar","bed"],"recovery_s":12.5,"robot_pose":{"x":1.5,"y":-2.25,)"
      R"("yaw":0.125},"state":"INCOMPLETE","time":"2026-12-21T17:00:00.125Z",)"
      R"("unsearched":[{"attempts":2,"location_id":"loc-5","location_name":"bed",)"
      R"("reason":"viewpoint not reached"}],"v":1})";
  auto read = DecodeEventPayload(row);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(*read, FullPayload());
  EXPECT_EQ(EncodeEventPayload(*read), row);
}

// A detection's level is a key of its own, left out when empty (so version 1 rows read as before).
TEST(EventPayloadTest, ADetectionsLevelSurvivesTheRoundTrip) {
  SearchEvent p;
  p.kind = EventKind::kDetection;
  p.detections = {EventDetection{}};
  p.detections[0].object = "keys";
  p.detections[0].level = "lower shelf";
  const std::string row = EncodeEventPayload(p);
  EXPECT_NE(row.find(R"("level":"lower shelf")"), std::string::npos) << row;
  auto read = DecodeEventPayload(row);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(*read, p);
}

TEST(EventPayloadTest, WhatIsNotAKnownVersionIsDataLoss) {
  for (const std::string bad :
       {"", "[]", "not json", R"({"kind":"NOTE"})", R"({"v":2,"kind":"NOTE"})", R"({"v":"1"})",
        R"({"v":1,"elapsed_s":"soon"})", R"({"v":1,"state":"DREAMING"})",
        R"({"v":1,"kind":"TELEPORTED"})"}) {
    auto read = DecodeEventPayload(bad);
    ASSERT_FALSE(read.ok()) << bad;
    EXPECT_EQ(read.status().code(), StatusCode::kDataLoss) << bad;
  }
  EXPECT_NE(DecodeEventPayload(R"({"v":2})").status().message().find("version 2"),
            std::string::npos);
}

// The payloads earlier versions stored: the API's JSON (lowerCamelCase, compact), as
// MessageToJsonString wrote it, and the interrupted search's FINISHED event.
TEST(EventPayloadTest, TheMigrationConvertsTheApisJsonThatEarlierVersionsStored) {
  TempDir dir;
  const auto& all = SeekdMigrations();
  const auto converting = std::find_if(
      all.begin(), all.end(), [](const Migration& m) { return m.name == "event_payloads"; });
  ASSERT_NE(converting, all.end());
  const std::vector<Migration> before(all.begin(), converting);
  const std::vector<std::string> old_rows = {
      R"({"searchId":"search-1","kind":"STATE_CHANGED","state":"RUNNING","time":"2026-12-20T10:00:00.5Z"})",
      R"({"searchId":"search-1","kind":"DETECTION","elapsedS":185.22499999999999,)"
      R"("robotPose":{"x":1.5,"y":-2.25,"yaw":0.125},"locationId":"loc-3",)"
      R"("locationName":"\"locationName\":","detections":[{"object":"keys","confidence":0.875,)"
      R"("position":{"x":1.25,"y":2.5},"accepted":true,"photoId":"photo-4"}],)"
      R"("locationsDone":4,"locationsTotal":5,"found":["keys"]})",
      R"({"searchId":"search-1","kind":"FINISHED","state":"INCOMPLETE",)"
      R"("unsearched":[{"locationId":"loc-5","locationName":"bed","attempts":2}],"recoveryS":12.5})",
      "{}"};
  {
    auto old = Database::Open(dir.path() / "seekd.db", before).value();
    ASSERT_TRUE(MapRepository(*old).Create(ArenaMap()).ok());
    Transaction tx(*old);
    ASSERT_TRUE(tx.begin_status().ok());
    ASSERT_TRUE(old->Exec("INSERT INTO searches (map_id, robot_id, targets, strategy, "
                          "cost_function, request, state, created_at) VALUES (1, 'sim-1', "
                          "'[\"keys\"]', 'step-by-step', 'normal', '{}', 'INCOMPLETE', 'then')")
                    .ok());
    for (size_t i = 0; i < old_rows.size(); ++i) {
      auto st = old->Prepare("INSERT INTO search_events VALUES (1, ?1, 'NOTE', ?2, 'then')");
      ASSERT_TRUE(st.ok()) << st.status().ToString();
      st->Bind(1, static_cast<std::int64_t>(i + 1)).Bind(2, old_rows[i]);
      ASSERT_TRUE(st->Run().ok());
    }
    ASSERT_TRUE(tx.Commit().ok());
  }
  auto db = Database::Open(dir.path() / "seekd.db", all);
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  auto rows = SearchRepository(**db).EventsAfter("search-1", 0, 10);
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  ASSERT_EQ(rows->size(), old_rows.size());
  std::vector<SearchEvent> read;
  for (const auto& r : *rows) {
    auto p = DecodeEventPayload(r.payload_json);
    ASSERT_TRUE(p.ok()) << r.payload_json << ": " << p.status().ToString();
    EXPECT_EQ(r.payload_json.find("Id\""), std::string::npos) << r.payload_json;
    read.push_back(*p);
  }
  EXPECT_EQ(read[0].state, SearchState::kRunning);
  EXPECT_EQ(read[0].time, "2026-12-20T10:00:00.5Z");
  EXPECT_EQ(read[1].kind, EventKind::kDetection);
  EXPECT_EQ(read[1].elapsed_s, 185.22499999999999);  // the number is kept as written
  EXPECT_EQ(read[1].robot_pose, (Pose2D{1.5, -2.25, 0.125}));
  EXPECT_EQ(read[1].location_id, "loc-3");
  EXPECT_EQ(read[1].location_name, "\"locationName\":");  // a value is never taken for a key
  ASSERT_EQ(read[1].detections.size(), 1u);
  EXPECT_EQ(read[1].detections[0].photo_id, "photo-4");
  EXPECT_EQ(read[1].detections[0].position, Eigen::Vector2d(1.25, 2.5));
  EXPECT_EQ(read[1].locations_done, 4);
  EXPECT_EQ(read[1].locations_total, 5);
  ASSERT_EQ(read[2].unsearched.size(), 1u);
  EXPECT_EQ(read[2].unsearched[0], (EventUnsearched{"loc-5", "bed", "", 2}));
  EXPECT_EQ(read[2].recovery_s, 12.5);
  EXPECT_EQ(read[3], SearchEvent{});
}

}  // namespace
}  // namespace seekd::storage
