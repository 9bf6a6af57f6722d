#include "seekd/maps/geojson.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace seekd::maps {
namespace {

using seekd::testing::ReadFile;
using seekd::testing::ReferenceData;

GridInfo ArenaGrid() {
  GridInfo g;
  g.resolution = 0.05;
  g.width = 200;
  g.height = 160;
  return g;
}

std::string Collection(const std::string& features) {
  return R"({"type": "FeatureCollection", "features": [)" + features + "]}";
}

std::string Feature(const std::string& name, const std::string& coords,
                    const std::string& priors = R"({"keys": "likely"})") {
  return R"({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [)" + coords +
         R"(]}, "properties": {"name": ")" + name + R"(", "height_m": 0.7, "priors": )" + priors +
         "}}";
}

const std::string kSquare = "[[1, 1], [2, 1], [2, 2], [1, 2], [1, 1]]";

TEST(GeoJsonTest, ParsesTheReferenceArena) {
  const GridInfo grid = ArenaGrid();
  auto specs = ParseLocationsGeoJson(ReadFile(ReferenceData("arena.geojson")), &grid);
  ASSERT_TRUE(specs.ok()) << specs.status().ToString();
  ASSERT_EQ(specs->size(), 5u);
  const LocationSpec& bar = (*specs)[0];
  EXPECT_EQ(bar.name, "bar");
  EXPECT_EQ(bar.polygon.size(), 4u);  // the closing vertex is dropped
  EXPECT_DOUBLE_EQ(bar.height_m, 1.1);
  EXPECT_EQ(bar.priors.at("keys"), PriorCategory::kLikely);
  EXPECT_EQ(bar.priors.at("remote"), PriorCategory::kImpossible);
  EXPECT_EQ((*specs)[4].name, "bed");
}

TEST(GeoJsonTest, WriteThenParseGivesEqualSpecs) {
  const GridInfo grid = ArenaGrid();
  auto specs = ParseLocationsGeoJson(ReadFile(ReferenceData("arena.geojson")), &grid);
  ASSERT_TRUE(specs.ok());
  (*specs)[0].polygon[0] = {6.8000000000000007, 3.0000000000000004};  // awkward doubles
  const std::string text = WriteLocationsGeoJson("arena", *specs);
  auto again = ParseLocationsGeoJson(text, &grid);
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(*again, *specs);
  EXPECT_EQ(WriteLocationsGeoJson("arena", *again), text);
}

TEST(GeoJsonTest, ObjectsCategoriesAreReadBesideTheFeaturesAndWrittenBack) {
  const std::string text = R"({"type": "FeatureCollection", "features": [],
      "objects": {"mum": {"categories": ["person"]}, "slippers": {"categories": ["shoes", "box"]}}})";
  auto categories = ParseObjectCategories(text);
  ASSERT_TRUE(categories.ok()) << categories.status().ToString();
  EXPECT_EQ(*categories, (ObjectCategories{{"mum", {"person"}}, {"slippers", {"shoes", "box"}}}));
  EXPECT_TRUE(ParseObjectCategories(R"({"type": "FeatureCollection", "features": []})")->empty());
  EXPECT_EQ(*ParseObjectCategories(WriteLocationsGeoJson("arena", {}, *categories)), *categories);
  for (const char* bad : {R"({"objects": []})", R"({"objects": {"Mum": {"categories": []}}})",
                          R"({"objects": {"mum": {"categories": "person"}}})",
                          R"({"objects": {"mum": {"categories": [7]}}})"}) {
    EXPECT_EQ(ParseObjectCategories(bad).status().code(), StatusCode::kInvalidArgument) << bad;
  }
}

TEST(GeoJsonTest, NamesTheBadFeatureAndWhy) {
  const GridInfo grid = ArenaGrid();
  const std::string text = Collection(Feature("good", kSquare) + "," +
                                      Feature("bow tie", "[[1, 1], [2, 2], [2, 1], [1, 2]]"));
  auto specs = ParseLocationsGeoJson(text, &grid);
  ASSERT_FALSE(specs.ok());
  EXPECT_EQ(specs.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(specs.status().message().find("feature 1 ('bow tie')"), std::string::npos)
      << specs.status().message();
  EXPECT_NE(specs.status().message().find("self-intersecting"), std::string::npos);
}

// Regression: a "type" of the wrong JSON kind threw out of the parser, and
// the server answered UNKNOWN.
TEST(GeoJsonTest, ATypeOfTheWrongKindIsAnErrorNotAnException) {
  const GridInfo grid = ArenaGrid();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"type": 1})", "FeatureCollection"},
      {R"({"type": null, "features": []})", "FeatureCollection"},
      {Collection(R"({"type": 7})"), "feature 0"},
      {Collection(R"({"type": "Feature", "geometry": {"type": []}, "properties": {"name": "p"}})"),
       "got 'none'"},
  };
  for (const auto& [text, part] : cases) {
    Result<std::vector<LocationSpec>> specs = Status::Internal("not run");
    ASSERT_NO_THROW(specs = ParseLocationsGeoJson(text, &grid)) << text;
    ASSERT_FALSE(specs.ok()) << text;
    EXPECT_EQ(specs.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(specs.status().message().find(part), std::string::npos)
        << text << " -> " << specs.status().message();
  }
}

TEST(GeoJsonTest, RejectsEachKindOfBadFeature) {
  const GridInfo grid = ArenaGrid();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not json", "does not parse"},
      {R"({"type": "Feature"})", "FeatureCollection"},
      {Collection(Feature("x", kSquare, R"({"keys": "perhaps"})")), "unknown category 'perhaps'"},
      {Collection(Feature("x", kSquare, R"({"Keys!": "likely"})")), "object name"},
      {Collection(Feature("x", "[[1, 1], [2, 1]]")), "at least 3"},
      {Collection(Feature("x", "[[1, 1], [20, 1], [20, 2]]")), "outside the map"},
      {Collection(Feature("", kSquare)), "must not be empty"},
      {Collection(Feature("a", kSquare) + "," + Feature("a", kSquare)), "earlier feature"},
      {Collection(R"({"type": "Feature", "geometry": {"type": "Point", "coordinates": [1, 1]},
                    "properties": {"name": "p"}})"),
       "must be a Polygon"},
      {Collection(Feature("x", kSquare + ", " + kSquare)), "holes"},
  };
  for (const auto& [text, part] : cases) {
    auto specs = ParseLocationsGeoJson(text, &grid);
    ASSERT_FALSE(specs.ok()) << text;
    EXPECT_EQ(specs.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(specs.status().message().find(part), std::string::npos)
        << text << " -> " << specs.status().message();
  }
}

// A feature of the unit square with `levels` as its levels property.
std::string WithLevels(const std::string& levels) {
  return Collection(R"({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [)" +
                    kSquare + R"(]}, "properties": {"name": "shelves", "levels": )" + levels +
                    "}}");
}

TEST(GeoJsonTest, LevelsAreReadLowestFirstAndSetTheHeight) {
  const GridInfo grid = ArenaGrid();
  auto specs = ParseLocationsGeoJson(
      WithLevels(R"([{"height_m": 0.5, "open_sides": [3], "priors": {"mug": "likely"}},
                     {"height_m": 0.1, "polygon": [[1, 1], [2, 1], [2, 1.5], [1, 1.5]]}])"),
      &grid);
  ASSERT_TRUE(specs.ok()) << specs.status().ToString();
  const LocationSpec& s = specs->front();
  ASSERT_EQ(s.levels.size(), 2u);
  EXPECT_DOUBLE_EQ(s.levels[0].height_m, 0.1);
  EXPECT_EQ(s.levels[0].polygon.size(), 4u);
  EXPECT_DOUBLE_EQ(s.levels[1].height_m, 0.5);
  EXPECT_EQ(s.levels[1].open_sides, std::vector<int>{3});
  EXPECT_EQ(s.levels[1].priors.at("mug"), PriorCategory::kLikely);
  EXPECT_DOUBLE_EQ(s.height_m, 0.5);  // the highest level's
  // Written and read back equal; without levels nothing is written for them.
  auto again = ParseLocationsGeoJson(WriteLocationsGeoJson("m", *specs), &grid);
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(*again, *specs);
  auto flat = ParseLocationsGeoJson(Collection(Feature("flat", kSquare)), &grid);
  ASSERT_TRUE(flat.ok());
  EXPECT_TRUE(flat->front().levels.empty());
  EXPECT_EQ(WriteLocationsGeoJson("m", *flat).find("levels"), std::string::npos);
}

// A TV cabinet whose lower shelf holds the remote and whose top the cup: each level's own priors,
// a level without priors has the location's, and the location is as likely as its likeliest level.
TEST(GeoJsonTest, PriorsPerLevelFallBackToTheLocations) {
  LocationSpec cabinet;
  cabinet.priors = {{"cup", PriorCategory::kUnlikely}, {"keys", PriorCategory::kLikely}};
  cabinet.levels = {{0.1, {}, {}, {{"remote", PriorCategory::kLikely}}},
                    {0.5, {}, {}, {}},
                    {0.9, {}, {}, {{"cup", PriorCategory::kGuaranteed}}}};
  EXPECT_EQ(PriorOnLevel(cabinet, 0, "remote"), PriorCategory::kLikely);
  EXPECT_EQ(PriorOnLevel(cabinet, 0, "keys"), PriorCategory::kUnlikely);  // named elsewhere
  EXPECT_EQ(PriorOnLevel(cabinet, 1, "keys"), PriorCategory::kLikely);    // the location's
  EXPECT_EQ(PriorOn(cabinet, "cup"), PriorCategory::kGuaranteed);
  EXPECT_EQ(PriorOn(cabinet, "remote"), PriorCategory::kLikely);
  EXPECT_EQ(PriorOn(cabinet, "phone"), PriorCategory::kUnlikely);
  EXPECT_EQ(LevelsMostLikelyFirst(cabinet, {"remote"}), (std::vector<std::size_t>{0, 2, 1}));
  EXPECT_EQ(LevelsMostLikelyFirst(cabinet, {"cup", "keys"}), (std::vector<std::size_t>{2, 1, 0}));
  // Without priors of their own the levels are the location's, the highest first.
  cabinet.levels[0].priors.clear();
  cabinet.levels[2].priors.clear();
  EXPECT_EQ(PriorOn(cabinet, "cup"), PriorCategory::kUnlikely);
  EXPECT_EQ(LevelsMostLikelyFirst(cabinet, {"cup"}), (std::vector<std::size_t>{2, 1, 0}));
}

TEST(GeoJsonTest, RejectsEachKindOfBadLevelNamingIt) {
  const GridInfo grid = ArenaGrid();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"([{"height_m": 3.2}])", "levels[0]: height_m 3.2"},
      {R"([{"height_m": -0.1}])", "levels[0]: height_m -0.1"},
      {R"([{"height_m": 0.4}, {"height_m": 0.4}])", "levels[0] and levels[1] are both at 0.4"},
      {R"([{"height_m": 0.2, "polygon": [[1, 1], [2.5, 1], [2.5, 2], [1, 2]]}])",
       "levels[0]: polygon vertex 1"},
      {R"([{"height_m": 0.2, "open_sides": [4]}])", "levels[0]: open_sides: 4 is not an edge"},
      {R"([{"height_m": 0.2, "open_sides": [1, 1]}])", "names edge 1 twice"},
      {R"([{"height_m": "low"}])", "levels[0]: height_m must be a number"},
      {R"({"height_m": 0.2})", "levels must be a list"},
      {R"([{"height_m": 0.2, "priors": {"mug": "often"}}])", "unknown category 'often'"},
      {R"([{"height_m": 0.1}, {"height_m": 0.2}, {"height_m": 0.3}, {"height_m": 0.4},
           {"height_m": 0.5}, {"height_m": 0.6}, {"height_m": 0.7}, {"height_m": 0.8},
           {"height_m": 0.9}])",
       "at most 8 levels"},
  };
  for (const auto& [levels, says] : cases) {
    auto specs = ParseLocationsGeoJson(WithLevels(levels), &grid);
    ASSERT_FALSE(specs.ok()) << levels;
    EXPECT_EQ(specs.status().code(), StatusCode::kInvalidArgument) << levels;
    EXPECT_NE(specs.status().message().find(says), std::string::npos)
        << levels << " -> " << specs.status().message();
  }
}

}  // namespace
}  // namespace seekd::maps
