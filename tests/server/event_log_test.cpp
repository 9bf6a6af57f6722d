// The event log's posted events: queued without waiting, stored by a committer in
// the order they were posted among the appended ones, and waited for by Flush.
#include "seekd/server/event_log.hpp"

#include <gtest/gtest.h>

#include <set>
#include <thread>
#include <vector>

#include "seekd/storage/repositories.hpp"
#include "seekd/storage/search_repository.hpp"
#include "test_support.hpp"

namespace seekd::server {
namespace {

using seekd::testing::ReadFile;
using seekd::testing::ReferenceData;

class EventLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db = storage::Database::Open(dir.path() / "seekd.db", storage::SeekdMigrations()).value();
    storage::NewMap map;
    map.name = "arena";
    map.yaml_text = ReadFile(ReferenceData("arena.yaml"));
    map.image = ReadFile(ReferenceData("arena.pgm"));
    map.yaml = maps::ParseMapYaml(map.yaml_text).value();
    map.grid = maps::DecodeMapImage(map.yaml, map.image).value();
    const auto map_id = storage::MapRepository(*db).Create(map).value().id;
    for (int i = 0; i < 4; ++i) {
      searches.push_back(
          storage::SearchRepository(*db)
              .Create({map_id, "sim-1", {"keys"}, "step-by-step", "normal", "{}", ""})
              .value()
              .id);
    }
    log = std::make_unique<EventLog>(*db);
  }

  static v1::SearchEvent Told(int k) {
    v1::SearchEvent e;
    e.set_kind(v1::SearchEvent::POSE);
    e.set_message(std::to_string(k));
    return e;
  }

  std::vector<std::string> Messages(const std::string& id) {
    std::vector<std::string> out;
    auto events = log->After(id, 0, 10000);
    EXPECT_TRUE(events.ok()) << events.status().ToString();
    if (!events.ok()) return out;
    for (const auto& e : *events) {
      EXPECT_EQ(e.sequence(), static_cast<std::int64_t>(out.size()) + 1);
      out.push_back(e.message());
    }
    return out;
  }

  seekd::testing::TempDir dir;
  std::unique_ptr<storage::Database> db;
  std::vector<std::string> searches;
  std::unique_ptr<EventLog> log;
};

// Every field of an event, as a search fills them.
v1::SearchEvent FullEvent() {
  v1::SearchEvent e;
  e.set_kind(v1::SearchEvent::FINISHED);
  e.set_elapsed_s(93.662);
  e.mutable_robot_pose()->set_x(1.5);
  e.mutable_robot_pose()->set_y(-2.25);
  e.mutable_robot_pose()->set_yaw(0.5);
  e.set_location_id("loc-2");
  e.set_location_name("kitchen table");
  auto* d = e.add_detections();
  d->set_object("keys");
  d->set_confidence(0.91);
  d->mutable_position()->set_x(2.0);
  d->set_accepted(true);
  d->set_photo_id("photo-1");
  d->set_category("mug");
  d->set_level("lower shelf");
  d->set_reason("seen twice");
  d->mutable_box()->set_width(64);
  e.set_message("1 location not searched");
  e.set_state(v1::INCOMPLETE);
  e.set_locations_done(3);
  e.set_locations_total(4);
  e.add_found("keys");
  e.add_order("bar");
  auto* u = e.add_unsearched();
  u->set_location_id("loc-4");
  u->set_location_name("bed");
  u->set_reason("viewpoint not reached");
  u->set_attempts(2);
  e.set_recovery_s(4.25);
  e.set_robot("sim-2");
  return e;
}

// The log stores seekd's own form, with none of the API's JSON names, so renaming a field of
// the API leaves stored rows readable; what is read back is the event that was stored.
TEST_F(EventLogTest, AnEventIsStoredInSeekdsOwnFormAndReadBackWhole) {
  const v1::SearchEvent sent = FullEvent();
  ASSERT_TRUE(log->Append(searches[0], sent).ok());
  std::string payload;
  {
    auto read = db->Read();
    auto st = db->Prepare("SELECT payload FROM search_events");
    ASSERT_TRUE(st.ok());
    ASSERT_TRUE(st->Step().ok());
    payload = st->ColumnText(0);
  }
  EXPECT_EQ(payload.rfind(R"({"detections":)", 0), 0u) << payload;
  EXPECT_NE(payload.find(R"("v":1)"), std::string::npos) << payload;
  for (const char* api_name : {"elapsedS", "robotPose", "locationName", "photoId", "locationsDone",
                               "recoveryS", "searchId"}) {
    EXPECT_EQ(payload.find(api_name), std::string::npos) << api_name << " in " << payload;
  }
  auto events = log->After(searches[0], 0, 10);
  ASSERT_TRUE(events.ok()) << events.status().ToString();
  ASSERT_EQ(events->size(), 1u);
  v1::SearchEvent read = events->front();
  EXPECT_EQ(read.sequence(), 1);
  EXPECT_EQ(read.search_id(), searches[0]);
  EXPECT_GT(read.time().seconds(), 1'700'000'000);
  read.clear_sequence();
  read.clear_search_id();
  read.clear_time();
  EXPECT_EQ(read.SerializeAsString(), sent.SerializeAsString()) << read.DebugString();
}

// Every field of the API's event (and of its detections and unsearched locations) is set by
// FullEvent, so a field added to the API and left out of the stored form fails the test above.
TEST_F(EventLogTest, TheFullEventSetsEveryFieldTheApiHas) {
  const auto set_everywhere = [](const google::protobuf::Message& m,
                                 std::set<std::string> row_fields) {
    const auto* d = m.GetDescriptor();
    const auto* r = m.GetReflection();
    for (int i = 0; i < d->field_count(); ++i) {
      const auto* f = d->field(i);
      if (row_fields.count(f->name())) continue;
      const bool set = f->is_repeated() ? r->FieldSize(m, f) > 0 : r->HasField(m, f);
      EXPECT_TRUE(set) << f->full_name() << " is not in FullEvent (nor, perhaps, stored)";
    }
  };
  const v1::SearchEvent e = FullEvent();
  set_everywhere(e, {"sequence", "search_id", "time"});  // the row's and the log's own
  set_everywhere(e.detections(0), {});
  set_everywhere(e.unsearched(0), {});
}

// A row this seekd cannot read is reported as lost data, naming the event, not skipped.
TEST_F(EventLogTest, AnUnreadableStoredEventIsDataLoss) {
  ASSERT_TRUE(storage::SearchRepository(*db).AppendEvent(searches[1], "NOTE", R"({"v":9})").ok());
  auto events = log->After(searches[1], 0, 10);
  ASSERT_FALSE(events.ok());
  EXPECT_EQ(events.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(events.status().message().find("event 1 of " + searches[1]), std::string::npos)
      << events.status().message();
}

TEST_F(EventLogTest, PostedEventsKeepTheirOrderAmongAppendedOnesAndFlushWaitsForThem) {
  constexpr int kEvents = 200;
  std::vector<std::jthread> threads;
  for (const std::string& id : searches) {
    threads.emplace_back([&, id] {
      for (int k = 0; k < kEvents; ++k) {
        if (k % 10 == 9) {
          EXPECT_TRUE(log->Append(id, Told(k)).ok());
        } else {
          log->Post(id, Told(k));
        }
        if (k % 25 == 24) {
          EXPECT_TRUE(log->Flush(id).ok());
          EXPECT_EQ(Messages(id).size(), static_cast<std::size_t>(k) + 1) << "flushed after " << k;
        }
      }
    });
  }
  threads.clear();
  for (const std::string& id : searches) {
    const auto messages = Messages(id);
    ASSERT_EQ(messages.size(), static_cast<std::size_t>(kEvents));
    for (int k = 0; k < kEvents; ++k) EXPECT_EQ(messages[k], std::to_string(k));
  }
}

// What a subscriber hears: each stored event itself, and null for a halt; the feed hands out
// the events after any sequence it holds, as many as asked.
struct Listener : FeedSubscriber {
  void OnFeed(const EventLog::EventPtr& event) override {
    told.push_back(event ? event->sequence() : 0);
  }
  std::vector<std::int64_t> told;
};

TEST_F(EventLogTest, ASubscriberIsToldEachStoredEventAndTheFeedGivesWhatFollowsASequence) {
  Listener listener;
  auto subscription = EventLog::MakeSubscription(searches[0], &listener);
  log->Subscribe(subscription);
  for (int k = 1; k <= 3; ++k) ASSERT_EQ(log->Append(searches[0], Told(k)).value(), k);
  log->Halt(searches[0], Status::Unavailable("disk full"));
  log->Unsubscribe(subscription);
  EXPECT_EQ(listener.told, (std::vector<std::int64_t>{1, 2, 3, 0}));
  auto second = log->Next(searches[0], 1, 1);
  ASSERT_TRUE(second.ok());
  ASSERT_EQ(second->events.size(), 1u);
  EXPECT_EQ(second->events[0]->message(), "2");
  EXPECT_EQ(log->Next(searches[0], 1, 10)->events.size(), 2u);
  EXPECT_TRUE(log->Next(searches[0], 3, 10)->events.empty());
}

TEST_F(EventLogTest, APostedEventIsStoredAndToldWithoutAFlush) {
  log->Post(searches[0], Told(0));
  for (int i = 0; i < 100 && Messages(searches[0]).empty(); ++i) {
    log->WaitForNewer(searches[0], 0, std::chrono::milliseconds(50));
  }
  EXPECT_EQ(Messages(searches[0]), std::vector<std::string>{"0"});
  auto next = log->Next(searches[0], 0, 10);
  ASSERT_TRUE(next.ok());
  ASSERT_EQ(next->events.size(), 1u);
  EXPECT_EQ(next->events[0]->message(), "0");
}

TEST_F(EventLogTest, AFlushReportsAPostedEventThatCouldNotBeStoredOnce) {
  const std::string unknown = "search-999999";
  const Status appended = log->Append(unknown, Told(0)).status();
  ASSERT_FALSE(appended.ok());
  log->Post(unknown, Told(0));
  log->Post(searches[0], Told(1));
  const Status flushed = log->Flush(unknown);
  EXPECT_EQ(flushed.code(), appended.code()) << flushed.ToString();
  EXPECT_EQ(flushed.message(), appended.message());
  EXPECT_TRUE(log->Flush(unknown).ok()) << "a failure is reported to one Flush";
  EXPECT_TRUE(log->Flush(searches[0]).ok()) << "another search's events are not spoilt";
  EXPECT_EQ(Messages(searches[0]), std::vector<std::string>{"1"});
}

TEST_F(EventLogTest, EventsStillPostedAreStoredWhenTheLogEnds) {
  for (int k = 0; k < 50; ++k) log->Post(searches[1], Told(k));
  log.reset();
  log = std::make_unique<EventLog>(*db);
  EXPECT_EQ(Messages(searches[1]).size(), 50u);
}

}  // namespace
}  // namespace seekd::server
