#include "seekd/storage/repositories.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <thread>

#include "seekd/storage/image_repository.hpp"
#include "seekd/storage/memory_repository.hpp"
#include "seekd/storage/search_repository.hpp"
#include "test_support.hpp"

namespace seekd::storage {
namespace {

using seekd::testing::ReadFile;
using seekd::testing::ReferenceData;
using seekd::testing::TempDir;

NewMap ArenaMap(const std::string& name = "arena") {
  NewMap map;
  map.name = name;
  map.yaml_text = ReadFile(ReferenceData("arena.yaml"));
  map.image = ReadFile(ReferenceData("arena.pgm"));
  map.yaml = maps::ParseMapYaml(map.yaml_text).value();
  map.grid = maps::DecodeMapImage(map.yaml, map.image).value();
  return map;
}

std::vector<maps::LocationSpec> ArenaLocations() {
  maps::GridInfo grid;
  grid.width = 200;
  grid.height = 160;
  return maps::ParseLocationsGeoJson(ReadFile(ReferenceData("arena.geojson")), &grid).value();
}

struct RepositoriesTest : ::testing::Test {
  void SetUp() override {
    auto opened = Database::Open(dir.path() / "seekd.db", SeekdMigrations());
    ASSERT_TRUE(opened.ok()) << opened.status().ToString();
    db = std::move(opened).value();
  }
  TempDir dir;
  std::unique_ptr<Database> db;
};

TEST_F(RepositoriesTest, MigrationsAreRecordedAndNotReapplied) {
  auto applied = db->AppliedMigrations();
  ASSERT_TRUE(applied.ok());
  ASSERT_EQ(applied->size(), SeekdMigrations().size());
  EXPECT_EQ(applied->front(), 1);
  db.reset();
  // Reopening applies nothing new (a second CREATE TABLE would fail the open).
  auto reopened = Database::Open(dir.path() / "seekd.db", SeekdMigrations());
  ASSERT_TRUE(reopened.ok()) << reopened.status().ToString();
  EXPECT_EQ((*reopened)->AppliedMigrations()->size(), SeekdMigrations().size());
}

// Migration 3 rebuilds the searches table (a new state in its CHECK): searches made before it
// keep their rows, events and ids, and later ids do not reuse deleted ones.
TEST_F(RepositoriesTest, TheSearchesRebuildKeepsEverySearchAndItsEvents) {
  db.reset();
  std::filesystem::remove(dir.path() / "seekd.db");
  const std::vector<Migration> before(SeekdMigrations().begin(), SeekdMigrations().begin() + 2);
  {
    auto old = Database::Open(dir.path() / "seekd.db", before).value();
    ASSERT_TRUE(MapRepository(*old).Create(ArenaMap()).ok());
    // Rows as the version 2 schema has them (today's repository writes version 3's).
    Transaction tx(*old);
    ASSERT_TRUE(tx.begin_status().ok());
    for (int i = 1; i <= 3; ++i) {
      ASSERT_TRUE(old->Exec("INSERT INTO searches (map_id, robot_id, targets, strategy, "
                            "cost_function, request, state, created_at) VALUES (1, 'sim-1', "
                            "'[\"keys\"]', 'step-by-step', 'normal', '{}', 'EXHAUSTED', 'then')")
                      .ok());
      ASSERT_TRUE(old->Exec("INSERT INTO search_events VALUES (" + std::to_string(i) +
                            ", 1, 'NOTE', '{\"kind\": \"NOTE\"}', 'then')")
                      .ok());
    }
    ASSERT_TRUE(old->Exec("DELETE FROM searches WHERE id = 3").ok());
    ASSERT_TRUE(tx.Commit().ok());
  }
  auto opened = Database::Open(dir.path() / "seekd.db", SeekdMigrations());
  ASSERT_TRUE(opened.ok()) << opened.status().ToString();
  db = std::move(opened).value();
  SearchRepository searches(*db);
  auto kept = searches.Get("search-2");
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->last_sequence, 1);
  auto next =
      searches.Create({kept->map_id, "sim-1", {"keys"}, "step-by-step", "normal", "{}", ""});
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(next->id, "search-4");
  ASSERT_TRUE(searches
                  .UpdateWithEvent(next->id, SearchState::kIncomplete, {},
                                   "1 location not searched", "FINISHED", R"({"kind": "FINISHED"})",
                                   R"([{"location_name": "bar", "attempts": 2}])")
                  .ok());
  EXPECT_EQ(searches.Get(next->id)->state, SearchState::kIncomplete);
  EXPECT_NE(searches.Get(next->id)->unsearched_json.find("bar"), std::string::npos);
  // Events still cascade with their search.
  {
    Transaction tx(*db);
    ASSERT_TRUE(db->Exec("DELETE FROM searches WHERE id = 1").ok());
    ASSERT_TRUE(tx.Commit().ok());
  }
  auto read = db->Read();
  auto st = db->Prepare("SELECT COUNT(*) FROM search_events WHERE search_id = 1");
  ASSERT_TRUE(st.ok() && st->Step().value());
  EXPECT_EQ(st->ColumnInt(0), 0);
}

TEST_F(RepositoriesTest, AGroupCommitStoresItsEventsInOrderAndAFailingOneAlone) {
  auto map = MapRepository(*db).Create(ArenaMap());
  ASSERT_TRUE(map.ok());
  SearchRepository searches(*db);
  auto a = searches.Create({map->id, "sim-1", {"keys"}, "step-by-step", "normal", "{}", ""});
  auto b = searches.Create({map->id, "sim-2", {"keys"}, "step-by-step", "normal", "{}", ""});
  ASSERT_TRUE(a.ok() && b.ok());
  std::vector<PendingEvent> batch(5);
  const std::vector<std::string> owners = {a->id, b->id, "search-99", a->id, b->id};
  for (size_t i = 0; i < batch.size(); ++i) {
    batch[i].search_id = owners[i];
    batch[i].kind = "NOTE";
    batch[i].payload_json = R"({"kind": "NOTE"})";
  }
  batch[4].kind = "FINISHED";
  batch[4].state = SearchState::kExhausted;
  searches.AppendBatch(batch);
  ASSERT_TRUE(batch[0].sequence.ok() && batch[1].sequence.ok());
  EXPECT_EQ(*batch[0].sequence, 1);
  EXPECT_EQ(*batch[1].sequence, 1);
  EXPECT_FALSE(batch[2].sequence.ok());  // no such search: a foreign key refuses it
  EXPECT_EQ(batch[3].sequence.value(), 2);
  EXPECT_EQ(batch[4].sequence.value(), 2);
  EXPECT_EQ(searches.Get(b->id)->state, SearchState::kExhausted);
  EXPECT_EQ(searches.Get(a->id)->state, SearchState::kPending);
  EXPECT_EQ(searches.EventsAfter(a->id, 0, 10)->size(), 2u);
}

TEST_F(RepositoriesTest, TheMemoryIsStoredWithItsEventAndGoesWithItsMap) {
  auto map = MapRepository(*db).Create(ArenaMap());
  ASSERT_TRUE(map.ok());
  ASSERT_TRUE(ObjectRepository(*db).Create("glasses").ok());
  SearchRepository searches(*db);
  auto search =
      searches.Create({map->id, "sim-1", {"glasses"}, "step-by-step", "normal", "{}", ""});
  ASSERT_TRUE(search.ok());
  std::vector<PendingEvent> batch(1);
  batch[0].search_id = search->id;
  batch[0].kind = "FINISHED";
  batch[0].payload_json = R"({"kind": "FINISHED"})";
  batch[0].state = SearchState::kSucceeded;  // a map is deleted only without a running search
  batch[0].memory.sightings.push_back(
      {"glasses", map->id, "bed", 1.0, 7.5, 1000.0, search->id, 0.9, ""});
  batch[0].memory.sightings.push_back(  // an object deleted meanwhile is not remembered
      {"umbrella", map->id, "bed", 1.0, 7.5, 1000.0, search->id, 0.9, ""});
  batch[0].memory.outcomes.push_back(
      {search->id, "glasses", map->id, 1010.0, "bed", {"side table", "bar"}});
  searches.AppendBatch(batch);
  ASSERT_TRUE(batch[0].sequence.ok()) << batch[0].sequence.status().ToString();

  MemoryRepository memory(*db);
  auto last = memory.LastSighting("glasses", "");
  ASSERT_TRUE(last.ok() && last->has_value());
  EXPECT_EQ((*last)->location_name, "bed");
  EXPECT_EQ((*last)->search_id, search->id);
  EXPECT_DOUBLE_EQ((*last)->seen_at_s, 1000.0);
  auto outcomes = memory.Outcomes("glasses", "arena");
  ASSERT_TRUE(outcomes.ok());
  ASSERT_EQ(outcomes->size(), 1u);
  EXPECT_EQ((*outcomes)[0].found_at, std::optional<std::string>("bed"));
  EXPECT_EQ((*outcomes)[0].searched, (std::vector<std::string>{"side table", "bar"}));
  EXPECT_EQ(memory.LastSighting("umbrella", "").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(memory.Outcomes("glasses", "attic").status().code(), StatusCode::kNotFound);

  ASSERT_TRUE(MapRepository(*db).Delete("arena", /*force=*/true).ok());
  ASSERT_TRUE(MapRepository(*db).Create(ArenaMap()).ok());
  last = memory.LastSighting("glasses", "");
  ASSERT_TRUE(last.ok());
  EXPECT_FALSE(last->has_value()) << "the memory went with its map";
  EXPECT_TRUE(memory.Outcomes("glasses", "arena")->empty());
}

TEST_F(RepositoriesTest, AFailingMigrationLeavesNoTrace) {
  db.reset();
  std::vector<Migration> migrations = SeekdMigrations();
  migrations.push_back({99, "broken", "CREATE TABLE half_done(x INTEGER); SELECT * FROM nowhere;"});
  auto opened = Database::Open(dir.path() / "seekd.db", migrations);
  ASSERT_FALSE(opened.ok());
  EXPECT_NE(opened.status().message().find("migration 99"), std::string::npos);
  auto again = Database::Open(dir.path() / "seekd.db", SeekdMigrations());
  ASSERT_TRUE(again.ok());
  auto read = (*again)->Read();
  auto st = (*again)->Prepare("SELECT COUNT(*) FROM sqlite_master WHERE name = 'half_done'");
  ASSERT_TRUE(st.ok());
  ASSERT_TRUE(st->Step().value());
  EXPECT_EQ(st->ColumnInt(0), 0);
}

TEST_F(RepositoriesTest, TransactionRollsBackUnlessCommitted) {
  {
    Transaction tx(*db);
    ASSERT_TRUE(tx.begin_status().ok());
    ASSERT_TRUE(db->Exec("INSERT INTO objects(name) VALUES ('ghost')").ok());
  }
  auto objects = ObjectRepository(*db).List({});
  ASSERT_TRUE(objects.ok());
  EXPECT_TRUE(objects->items.empty());
}

// WAL readers: a read does not wait for a writer's open transaction, and sees what was
// committed, never what is in flight.
TEST_F(RepositoriesTest, AReadRunsBesideAnOpenWriteAndSeesOnlyCommittedRows) {
  ASSERT_TRUE(ObjectRepository(*db).Create("keys").ok());
  std::promise<void> written;
  std::promise<void> release;
  std::thread writer([&] {
    Transaction tx(*db);
    ASSERT_TRUE(db->Exec("INSERT INTO objects(name) VALUES ('ghost')").ok());
    written.set_value();
    release.get_future().wait();
    ASSERT_TRUE(tx.Commit().ok());
  });
  written.get_future().wait();
  auto listing = std::async(std::launch::async, [&] { return ObjectRepository(*db).List({}); });
  // A read serialised behind the writer would never return while the writer waits for us.
  ASSERT_EQ(listing.wait_for(std::chrono::seconds(30)), std::future_status::ready);
  auto objects = listing.get();
  release.set_value();
  writer.join();
  ASSERT_TRUE(objects.ok());
  ASSERT_EQ(objects->items.size(), 1u);
  EXPECT_EQ(objects->items[0].name, "keys");
  EXPECT_EQ(ObjectRepository(*db).List({})->items.size(), 2u);
}

TEST_F(RepositoriesTest, AReadScopeSeesOneSnapshotThroughout) {
  auto count = [&] {
    auto st = db->Prepare("SELECT COUNT(*) FROM objects");
    return st.ok() && st->Step().value() ? st->ColumnInt(0) : -1;
  };
  auto read = db->Read();
  EXPECT_EQ(count(), 0);
  std::thread([&] { ASSERT_TRUE(ObjectRepository(*db).Create("keys").ok()); }).join();
  EXPECT_EQ(count(), 0);  // the same snapshot
  std::int64_t after = -1;
  std::thread([&] {
    auto fresh = db->Read();
    after = count();
  }).join();
  EXPECT_EQ(after, 1);
}

TEST_F(RepositoriesTest, AStatementOutsideAScopeIsRefused) {
  auto st = db->Prepare("SELECT 1");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.status().code(), StatusCode::kInternal);
  EXPECT_EQ(db->Exec("DELETE FROM objects").code(), StatusCode::kInternal);
}

TEST_F(RepositoriesTest, MapCreateGetListDelete) {
  MapRepository maps(*db);
  auto created = maps.Create(ArenaMap());
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  EXPECT_EQ(created->id, "map-1");
  EXPECT_EQ(created->info.width, 200);
  EXPECT_FALSE(created->created_at.empty());
  EXPECT_EQ(maps.Create(ArenaMap()).status().code(), StatusCode::kAlreadyExists);

  EXPECT_EQ(maps.Get("arena")->id, "map-1");
  EXPECT_EQ(maps.Get("map-1")->name, "arena");
  EXPECT_EQ(maps.Get("nowhere").status().code(), StatusCode::kNotFound);

  auto grid = maps.LoadGrid("map-1");
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->cells(), ArenaMap().grid.cells());
  EXPECT_EQ(maps.LoadSource("arena")->image, ArenaMap().image);

  auto deleted = maps.Delete("arena", false);
  ASSERT_TRUE(deleted.ok());
  EXPECT_EQ(*deleted, 0);
  EXPECT_EQ(maps.Get("arena").status().code(), StatusCode::kNotFound);
}

TEST_F(RepositoriesTest, ListPagesThroughEveryMapOnce) {
  MapRepository maps(*db);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(maps.Create(ArenaMap("m" + std::to_string(i))).ok());
  std::vector<std::string> names;
  PageRequest page{0, 2};
  int pages = 0;
  while (true) {
    auto result = maps.List(page);
    ASSERT_TRUE(result.ok());
    ++pages;
    for (const auto& m : result->items) names.push_back(m.name);
    if (!result->next_after_row) break;
    page.after_row = *result->next_after_row;
  }
  EXPECT_EQ(pages, 3);
  EXPECT_EQ(names, (std::vector<std::string>{"m0", "m1", "m2", "m3", "m4"}));
}

// GetMap and ListMaps answer from a cache; every committed change to a map or its locations
// must show in the next answer, and what a transaction has not committed must not.
TEST_F(RepositoriesTest, TheMapsReadAfterAChangeShowIt) {
  MapRepository maps(*db);
  LocationRepository locations(*db);
  ASSERT_TRUE(maps.Create(ArenaMap()).ok());
  EXPECT_EQ(maps.Get("arena")->location_count, 0);
  EXPECT_EQ(maps.List({})->items.size(), 1u);
  ASSERT_TRUE(locations.Import("arena", ArenaLocations(), false).ok());
  EXPECT_EQ(maps.Get("arena")->location_count, 5);
  EXPECT_EQ(maps.List({})->items.at(0).location_count, 5);
  ASSERT_TRUE(locations.Delete(locations.ListAll("arena")->at(0).id).ok());
  EXPECT_EQ(maps.Get("map-1")->location_count, 4);
  {  // a transaction rolled back at the end of the block
    Transaction tx(*db);
    ASSERT_TRUE(db->Exec("DELETE FROM locations").ok());
    EXPECT_EQ(maps.Get("arena")->location_count, 0);  // the transaction sees its own writes
    auto other = std::async(std::launch::async, [&] { return maps.Get("arena"); }).get();
    EXPECT_EQ(other->location_count, 4);  // another thread sees what is committed
  }
  EXPECT_EQ(maps.Get("arena")->location_count, 4);
  ASSERT_TRUE(maps.Create(ArenaMap("hall")).ok());
  EXPECT_EQ(maps.List({})->items.size(), 2u);
  ASSERT_TRUE(maps.Delete("arena", true).ok());
  EXPECT_EQ(maps.Get("arena").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(maps.List({})->items.size(), 1u);
}

TEST_F(RepositoriesTest, ImportCreatesObjectsAndIsAllOrNothing) {
  ASSERT_TRUE(MapRepository(*db).Create(ArenaMap()).ok());
  LocationRepository locations(*db);
  auto imported = locations.Import("arena", ArenaLocations(), false);
  ASSERT_TRUE(imported.ok()) << imported.status().ToString();
  EXPECT_EQ(imported->locations.size(), 5u);
  EXPECT_EQ(imported->created_objects.size(), 6u);

  // A second import of the same file collides on the first name and writes nothing.
  auto again = locations.Import("arena", ArenaLocations(), false);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.status().code(), StatusCode::kAlreadyExists);
  EXPECT_NE(again.status().message().find("feature 0 ('bar')"), std::string::npos);
  EXPECT_EQ(locations.ListAll("arena")->size(), 5u);

  // replace_existing swaps them for the new set.
  auto replaced = locations.Import("arena", ArenaLocations(), true);
  ASSERT_TRUE(replaced.ok());
  EXPECT_EQ(locations.ListAll("arena")->size(), 5u);
  EXPECT_TRUE(replaced->created_objects.empty());
}

TEST_F(RepositoriesTest, MapWithLocationsIsDeletedOnlyWhenForced) {
  MapRepository maps(*db);
  ASSERT_TRUE(maps.Create(ArenaMap()).ok());
  ASSERT_TRUE(LocationRepository(*db).Import("arena", ArenaLocations(), false).ok());
  auto refused = maps.Delete("arena", false);
  EXPECT_EQ(refused.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_TRUE(maps.Get("arena").ok());
  auto forced = maps.Delete("arena", true);
  ASSERT_TRUE(forced.ok());
  EXPECT_EQ(*forced, 5);
  EXPECT_TRUE(ObjectRepository(*db).GetPriors("", "")->empty());
}

TEST_F(RepositoriesTest, LocationUpdateAndNameClash) {
  ASSERT_TRUE(MapRepository(*db).Create(ArenaMap()).ok());
  LocationRepository locations(*db);
  auto specs = ArenaLocations();
  auto bar = locations.Create("arena", specs[0]);
  auto table = locations.Create("arena", specs[1]);
  ASSERT_TRUE(bar.ok() && table.ok());

  maps::LocationSpec renamed = bar->spec;
  renamed.name = specs[1].name;
  EXPECT_EQ(locations.Update(bar->id, renamed).status().code(), StatusCode::kAlreadyExists);

  renamed.name = "counter";
  renamed.priors = {{"spoon", PriorCategory::kGuaranteed}};
  auto updated = locations.Update(bar->id, renamed);
  ASSERT_TRUE(updated.ok()) << updated.status().ToString();
  EXPECT_EQ(updated->spec, renamed);
  EXPECT_EQ(locations.Get(bar->id)->spec.name, "counter");
  EXPECT_TRUE(ObjectRepository(*db).Get("spoon").ok());

  EXPECT_TRUE(locations.Delete(bar->id).ok());
  EXPECT_EQ(locations.Get(bar->id).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(locations.Delete(bar->id).code(), StatusCode::kNotFound);
}

TEST_F(RepositoriesTest, ALocationsLevelsAreStoredAndAnUnreadableOneIsDataLoss) {
  ASSERT_TRUE(MapRepository(*db).Create(ArenaMap()).ok());
  LocationRepository locations(*db);
  maps::LocationSpec shelves = ArenaLocations()[0];
  shelves.levels = {{0.1, {}, {0, 2}, {{"shoes", PriorCategory::kLikely}}},
                    {1.1, shelves.polygon, {}, {}}};
  auto made = locations.Create("arena", shelves);
  ASSERT_TRUE(made.ok()) << made.status().ToString();
  EXPECT_EQ(locations.Get(made->id)->spec, shelves);
  shelves.levels.pop_back();
  ASSERT_TRUE(locations.Update(made->id, shelves).ok());
  EXPECT_EQ(locations.Get(made->id)->spec.levels, shelves.levels);

  {
    Transaction tx(*db);
    ASSERT_TRUE(db->Exec("UPDATE locations SET levels = '{\"height_m\": 1}'").ok());
    ASSERT_TRUE(tx.Commit().ok());
  }
  const auto read = locations.Get(made->id);
  EXPECT_EQ(read.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(read.status().message().find(made->id), std::string::npos) << read.status().message();
}

TEST_F(RepositoriesTest, PriorsSetClearAndFilter) {
  ASSERT_TRUE(MapRepository(*db).Create(ArenaMap()).ok());
  ASSERT_TRUE(LocationRepository(*db).Import("arena", ArenaLocations(), false).ok());
  ObjectRepository objects(*db);
  auto set = objects.SetPrior("loc-1", "glasses", PriorCategory::kGuaranteed);
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  EXPECT_EQ(set->location_name, "bar");
  auto glasses = objects.GetPriors("", "glasses");
  ASSERT_TRUE(glasses.ok());
  ASSERT_EQ(glasses->size(), 5u);
  EXPECT_EQ((*glasses)[0].category, PriorCategory::kGuaranteed);

  ASSERT_TRUE(objects.SetPrior("loc-1", "glasses", std::nullopt).ok());
  EXPECT_EQ(objects.GetPriors("", "glasses")->size(), 4u);
  EXPECT_EQ(objects.GetPriors("loc-1", "")->size(), 5u);

  EXPECT_EQ(objects.SetPrior("loc-99", "glasses", PriorCategory::kLikely).status().code(),
            StatusCode::kNotFound);
  EXPECT_EQ(objects.SetPrior("loc-1", "umbrella", PriorCategory::kLikely).status().code(),
            StatusCode::kNotFound);
  EXPECT_EQ(objects.GetPriors("", "umbrella").status().code(), StatusCode::kNotFound);
}

TEST_F(RepositoriesTest, ObjectDeleteIsRefusedWhilePriorsNameIt) {
  ASSERT_TRUE(MapRepository(*db).Create(ArenaMap()).ok());
  ASSERT_TRUE(LocationRepository(*db).Import("arena", ArenaLocations(), false).ok());
  ObjectRepository objects(*db);
  EXPECT_EQ(objects.Delete("keys", false).status().code(), StatusCode::kFailedPrecondition);
  auto deleted = objects.Delete("keys", true);
  ASSERT_TRUE(deleted.ok());
  EXPECT_EQ(*deleted, 5);
  EXPECT_EQ(objects.Get("keys").status().code(), StatusCode::kNotFound);
  ASSERT_TRUE(objects.Create("umbrella").ok());
  EXPECT_EQ(objects.Create("umbrella").status().code(), StatusCode::kAlreadyExists);
}

TEST_F(RepositoriesTest, AnObjectsCategoriesAreStoredInOrderAndReplaced) {
  ObjectRepository objects(*db);
  ASSERT_TRUE(objects.Create("slippers", {"shoes", "box"}).ok());
  ASSERT_TRUE(objects.Create("umbrella").ok());
  EXPECT_EQ(objects.Get("slippers")->categories, (std::vector<std::string>{"shoes", "box"}));
  EXPECT_TRUE(objects.Get("umbrella")->categories.empty());
  auto set = objects.SetCategories("umbrella", {"bottle"});
  ASSERT_TRUE(set.ok());
  EXPECT_EQ(set->name, "umbrella");
  auto listed = objects.List({0, 10});
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->items.size(), 2u);
  EXPECT_EQ(listed->items[1].categories, std::vector<std::string>{"bottle"});
  ASSERT_TRUE(objects.SetCategories("slippers", {}).ok());
  EXPECT_TRUE(objects.Get("slippers")->categories.empty());
  EXPECT_EQ(objects.SetCategories("boots", {"shoes"}).status().code(), StatusCode::kNotFound);
}

TEST_F(RepositoriesTest, PhotosOlderThanACutoffAreDeletedAndNoOthers) {
  auto map = MapRepository(*db).Create(ArenaMap());
  ASSERT_TRUE(map.ok());
  auto search =
      SearchRepository(*db).Create({map->id, "sim-1", {"mum"}, "step-by-step", "normal", "{}", ""});
  ASSERT_TRUE(search.ok());
  ImageRepository images(*db);
  const double day = 86400, t0 = 1.8e9;  // 2027
  auto old = images.AddPhoto(search->id, "mum", "jpeg-old", t0);
  auto recent = images.AddPhoto(search->id, "mum", "jpeg-new", t0 + 29.5 * day);
  ASSERT_TRUE(old.ok() && recent.ok());
  auto deleted = images.DeletePhotosBefore(t0 + 29.5 * day - 1);  // 30 days kept, at t0 + 59.5
  ASSERT_TRUE(deleted.ok()) << deleted.status().ToString();
  EXPECT_EQ(*deleted, 1);
  EXPECT_EQ(images.GetPhoto(*old).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(images.GetPhoto(*recent)->jpeg, "jpeg-new");
  EXPECT_EQ(*images.DeletePhotosBefore(t0 + 29.5 * day - 1), 0);
}

TEST_F(RepositoriesTest, EverythingSurvivesAReopen) {
  ASSERT_TRUE(MapRepository(*db).Create(ArenaMap()).ok());
  ASSERT_TRUE(LocationRepository(*db).Import("arena", ArenaLocations(), false).ok());
  db.reset();
  auto reopened = Database::Open(dir.path() / "seekd.db", SeekdMigrations());
  ASSERT_TRUE(reopened.ok());
  auto locations = LocationRepository(**reopened).ListAll("arena");
  ASSERT_TRUE(locations.ok());
  ASSERT_EQ(locations->size(), 5u);
  auto expected = ArenaLocations();
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_EQ((*locations)[i].spec, expected[i]);
}

TEST(RepositoriesIdTest, FormatAndParse) {
  EXPECT_EQ(FormatId("map", 12), "map-12");
  EXPECT_EQ(ParseId("map", "map-12"), 12);
  EXPECT_FALSE(ParseId("map", "loc-12"));
  EXPECT_FALSE(ParseId("map", "map-"));
  EXPECT_FALSE(ParseId("map", "map-1x"));
  EXPECT_FALSE(ParseId("map", "map-0"));
  EXPECT_FALSE(ParseId("map", "arena"));
}

}  // namespace
}  // namespace seekd::storage
