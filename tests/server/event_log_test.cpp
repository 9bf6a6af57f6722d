// The event log's posted events: queued without waiting, stored by a committer in
// the order they were posted among the appended ones, and waited for by Flush.
#include "seekd/server/event_log.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "seekd/storage/repositories.hpp"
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
