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

}  // namespace
}  // namespace seekd::maps
