// Service tests for the map, location and object APIs against a real server on loopback.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"
#include "seekd/maps/geojson.hpp"
#include "seekd/maps/image_codec.hpp"
#include "server_fixture.hpp"

namespace seekd::testing {
namespace {

using CatalogueServiceTest = ServerTest;

// Everything the server stores, as text, to check that a bad request changed nothing.
std::string Snapshot(ServerTest& t) {
  std::string out;
  v1::ListMapsResponse maps;
  EXPECT_TRUE(t.maps->ListMaps(ServerTest::Ctx().get(), {}, &maps).ok());
  for (auto m : maps.maps()) {
    out += m.DebugString();
    v1::ListLocationsRequest request;
    request.set_map(m.id());
    v1::ListLocationsResponse locations;
    EXPECT_TRUE(t.locations->ListLocations(ServerTest::Ctx().get(), request, &locations).ok());
    for (const auto& l : locations.locations()) {
      // Map fields print in hash order; sort them for a stable text.
      std::map<std::string, int> priors(l.priors().begin(), l.priors().end());
      v1::Location copy = l;
      copy.clear_priors();
      out += copy.DebugString();
      for (const auto& [o, c] : priors) out += o + "=" + std::to_string(c) + "\n";
    }
  }
  v1::ListObjectsResponse objects;
  EXPECT_TRUE(t.objects->ListObjects(ServerTest::Ctx().get(), {}, &objects).ok());
  out += objects.DebugString();
  v1::GetPriorsResponse priors;
  EXPECT_TRUE(t.objects->GetPriors(ServerTest::Ctx().get(), {}, &priors).ok());
  out += priors.DebugString();
  return out;
}

v1::Location Square(const std::string& map, const std::string& name, double x0, double y0,
                    double side) {
  v1::Location l;
  l.set_map_id(map);
  l.set_name(name);
  l.set_height_m(0.5);
  for (auto [dx, dy] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}}) {
    auto* p = l.add_polygon();
    p->set_x(x0 + dx * side);
    p->set_y(y0 + dy * side);
  }
  (*l.mutable_priors())["keys"] = v1::LIKELY;
  return l;
}

TEST_F(CatalogueServiceTest, ImportsTheArenaAndReadsItBack) {
  ImportArena();
  v1::GetMapRequest get;
  get.set_map("arena");
  v1::Map map;
  ASSERT_TRUE(maps->GetMap(Ctx().get(), get, &map).ok());
  EXPECT_EQ(map.width(), 200u);
  EXPECT_EQ(map.height(), 160u);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.05);
  EXPECT_EQ(map.free_cells() + map.occupied_cells() + map.unknown_cells(), 200u * 160u);
  EXPECT_EQ(map.location_count(), 5u);
  EXPECT_GT(map.create_time().seconds(), 0);

  v1::ListLocationsRequest list;
  list.set_map(map.id());
  v1::ListLocationsResponse response;
  ASSERT_TRUE(locations->ListLocations(Ctx().get(), list, &response).ok());
  ASSERT_EQ(response.locations_size(), 5);
  std::vector<std::string> names;
  for (const auto& l : response.locations()) names.push_back(l.name());
  EXPECT_EQ(names, (std::vector<std::string>{"bar", "kitchen table", "living room table",
                                             "side table", "bed"}));
  const v1::Location& bed = response.locations(4);
  EXPECT_EQ(bed.priors().at("phone"), v1::LIKELY);
  EXPECT_EQ(bed.priors().at("keys"), v1::IMPOSSIBLE);
  EXPECT_EQ(bed.polygon_size(), 4);
  EXPECT_DOUBLE_EQ(bed.polygon(2).x(), 2.2);

  v1::MapImage image;
  v1::GetMapImageRequest image_request;
  image_request.set_map("arena");
  ASSERT_TRUE(maps->GetMapImage(Ctx().get(), image_request, &image).ok());
  EXPECT_EQ(image.image_data(), ReadFile(ReferenceData("arena.pgm")));
}

// The map as a PNG: the map's cells at a whole scale, the furniture in colour on the grey map.
TEST_F(CatalogueServiceTest, RenderMapDrawsTheFurnitureInColourOnTheGreyMap) {
  ImportArena();
  v1::RenderMapRequest request;
  request.set_map("arena");
  v1::RenderedMap rendered;
  ASSERT_TRUE(maps->RenderMap(Ctx().get(), request, &rendered).ok());
  EXPECT_EQ(rendered.media_type(), "image/png");
  auto png = maps::DecodeImage(rendered.data());
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  ASSERT_GE(rendered.scale(), 1);
  EXPECT_EQ(png->width, 200 * rendered.scale());
  EXPECT_EQ(png->height, 160 * rendered.scale());
  ASSERT_EQ(png->channels, 3);
  auto rgb = [&](double x, double y) {  // the pixel at a map-frame point (the arena's origin 0)
    const int col = static_cast<int>(x / 0.05 * rendered.scale());
    const int row = static_cast<int>((160 - y / 0.05) * rendered.scale());
    const std::uint8_t* p = &png->pixels[(static_cast<size_t>(row) * png->width + col) * 3];
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  v1::ListLocationsRequest list;
  list.set_map("arena");
  v1::ListLocationsResponse listed;
  ASSERT_TRUE(locations->ListLocations(Ctx().get(), list, &listed).ok());
  for (const auto& l : listed.locations()) {
    double mx = 0, my = 0;  // inside, near the first corner: off the name in the middle
    for (const auto& p : l.polygon()) {
      mx += p.x() / l.polygon_size();
      my += p.y() / l.polygon_size();
    }
    const auto c = rgb(mx + 0.7 * (l.polygon(0).x() - mx), my + 0.7 * (l.polygon(0).y() - my));
    EXPECT_FALSE(c[0] == c[1] && c[1] == c[2]) << l.name() << " is not coloured";
  }
  const auto floor = rgb(5.0, 4.0);  // free floor in the middle of the arena
  EXPECT_TRUE(floor[0] == floor[1] && floor[1] == floor[2]);
  request.set_map("nowhere");
  EXPECT_EQ(maps->RenderMap(Ctx().get(), request, &rendered).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(CatalogueServiceTest, ExportThenReimportGivesEqualLocations) {
  ImportArena();
  v1::ExportLocationsRequest export_request;
  export_request.set_map("arena");
  v1::ExportLocationsResponse exported;
  ASSERT_TRUE(locations->ExportLocations(Ctx().get(), export_request, &exported).ok());

  v1::Map copy;
  ASSERT_TRUE(maps->ImportMap(Ctx().get(), ArenaImport("arena copy"), &copy).ok());
  v1::ImportLocationsRequest import_request;
  import_request.set_map("arena copy");
  import_request.set_geojson(exported.geojson());
  v1::ImportLocationsResponse imported;
  ASSERT_TRUE(locations->ImportLocations(Ctx().get(), import_request, &imported).ok());
  EXPECT_EQ(imported.locations_size(), 5);
  EXPECT_EQ(imported.created_objects_size(), 0);

  export_request.set_map("arena copy");
  v1::ExportLocationsResponse again;
  ASSERT_TRUE(locations->ExportLocations(Ctx().get(), export_request, &again).ok());
  const auto a = nlohmann::json::parse(exported.geojson());
  const auto b = nlohmann::json::parse(again.geojson());
  EXPECT_EQ(a["features"], b["features"]);
  // And the export matches the reference file feature for feature.
  const auto reference = nlohmann::json::parse(ReadFile(ReferenceData("arena.geojson")));
  ASSERT_EQ(a["features"].size(), reference["features"].size());
  for (size_t i = 0; i < reference["features"].size(); ++i) {
    EXPECT_EQ(a["features"][i]["geometry"], reference["features"][i]["geometry"]);
    EXPECT_EQ(a["features"][i]["properties"]["priors"],
              reference["features"][i]["properties"]["priors"]);
  }
}

TEST_F(CatalogueServiceTest, LocationCrudAndPriors) {
  ImportArena();
  v1::CreateLocationRequest create;
  *create.mutable_location() = Square("arena", "shelf", 4.0, 5.0, 0.5);
  v1::Location shelf;
  ASSERT_TRUE(locations->CreateLocation(Ctx().get(), create, &shelf).ok());
  EXPECT_EQ(shelf.map_id(), "map-1");

  v1::UpdateLocationRequest update;
  update.mutable_location()->set_id(shelf.id());
  update.mutable_location()->set_height_m(1.8);
  update.mutable_update_mask()->add_paths("height_m");
  v1::Location updated;
  ASSERT_TRUE(locations->UpdateLocation(Ctx().get(), update, &updated).ok());
  EXPECT_DOUBLE_EQ(updated.height_m(), 1.8);
  EXPECT_EQ(updated.name(), "shelf");  // untouched by the mask
  EXPECT_EQ(updated.polygon_size(), 4);

  v1::SetPriorRequest set;
  set.set_location_id(shelf.id());
  set.set_object("glasses");
  set.set_category(v1::GUARANTEED);
  v1::Prior prior;
  ASSERT_TRUE(objects->SetPrior(Ctx().get(), set, &prior).ok());
  EXPECT_EQ(prior.location_name(), "shelf");
  v1::GetPriorsRequest get_priors;
  get_priors.set_location_id(shelf.id());
  v1::GetPriorsResponse priors;
  ASSERT_TRUE(objects->GetPriors(Ctx().get(), get_priors, &priors).ok());
  ASSERT_EQ(priors.priors_size(), 2);  // glasses and keys

  v1::DeleteLocationRequest del;
  del.set_id(shelf.id());
  v1::DeleteLocationResponse deleted;
  ASSERT_TRUE(locations->DeleteLocation(Ctx().get(), del, &deleted).ok());
  v1::GetLocationRequest get;
  get.set_id(shelf.id());
  v1::Location gone;
  EXPECT_EQ(locations->GetLocation(Ctx().get(), get, &gone).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

// A bookcase's shelves, given in any order: kept lowest first, the location's height the top
// shelf's; a shelf's own outline, open side and priors are kept, and an export and re-import
// gives them back.
TEST_F(CatalogueServiceTest, ALocationsLevelsAreKeptLowestFirstAndExported) {
  ImportArena();
  v1::CreateLocationRequest create;
  *create.mutable_location() = Square("arena", "bookcase", 4.0, 5.0, 0.5);
  auto* top = create.mutable_location()->add_levels();
  top->set_height_m(1.2);
  auto* low = create.mutable_location()->add_levels();
  low->set_height_m(0.1);
  for (auto [x, y] : {std::pair{4.0, 5.0}, {4.5, 5.0}, {4.5, 5.3}, {4.0, 5.3}}) {
    auto* p = low->add_polygon();
    p->set_x(x);
    p->set_y(y);
  }
  low->add_open_sides(0);
  (*low->mutable_priors())["shoes"] = v1::LIKELY;
  v1::Location made;
  ASSERT_TRUE(locations->CreateLocation(Ctx().get(), create, &made).ok());
  v1::GetLocationRequest get;
  get.set_id(made.id());
  v1::Location stored;
  ASSERT_TRUE(locations->GetLocation(Ctx().get(), get, &stored).ok());
  ASSERT_EQ(stored.levels_size(), 2);
  EXPECT_DOUBLE_EQ(stored.levels(0).height_m(), 0.1);
  EXPECT_DOUBLE_EQ(stored.levels(1).height_m(), 1.2);
  EXPECT_DOUBLE_EQ(stored.height_m(), 1.2);
  EXPECT_EQ(stored.levels(0).polygon_size(), 4);
  EXPECT_EQ(stored.levels(1).polygon_size(), 0);
  ASSERT_EQ(stored.levels(0).open_sides_size(), 1);
  EXPECT_EQ(stored.levels(0).priors().at("shoes"), v1::LIKELY);

  v1::ExportLocationsRequest ex;
  ex.set_map("arena");
  v1::ExportLocationsResponse exported;
  ASSERT_TRUE(locations->ExportLocations(Ctx().get(), ex, &exported).ok());
  auto specs = maps::ParseLocationsGeoJson(exported.geojson(), nullptr);
  ASSERT_TRUE(specs.ok()) << specs.status().ToString();
  const auto it = std::find_if(specs->begin(), specs->end(),
                               [](const maps::LocationSpec& s) { return s.name == "bookcase"; });
  ASSERT_NE(it, specs->end());
  ASSERT_EQ(it->levels.size(), 2u);
  EXPECT_EQ(it->levels[0].open_sides, std::vector<int>{0});
  EXPECT_EQ(it->levels[0].priors.at("shoes"), PriorCategory::kLikely);
}

TEST_F(CatalogueServiceTest, PagesThroughLocations) {
  ImportArena();
  v1::ListLocationsRequest request;
  request.set_map("arena");
  request.set_page_size(2);
  std::vector<std::string> ids;
  int pages = 0;
  do {
    v1::ListLocationsResponse response;
    ASSERT_TRUE(locations->ListLocations(Ctx().get(), request, &response).ok());
    for (const auto& l : response.locations()) ids.push_back(l.id());
    request.set_page_token(response.next_page_token());
    ++pages;
  } while (!request.page_token().empty());
  EXPECT_EQ(pages, 3);
  EXPECT_EQ(ids, (std::vector<std::string>{"loc-1", "loc-2", "loc-3", "loc-4", "loc-5"}));
}

struct BadRequest {
  std::string what;
  grpc::StatusCode expected;
  std::function<grpc::Status(ServerTest&)> call;
};

std::vector<BadRequest> BadRequests() {
  auto import_with = [](std::string name, std::string yaml, std::string image) {
    return [=](ServerTest& t) {
      v1::ImportMapRequest r = t.ArenaImport(name);
      if (!yaml.empty()) r.set_yaml(yaml);
      if (!image.empty()) r.set_image_data(image);
      v1::Map m;
      return t.maps->ImportMap(ServerTest::Ctx().get(), r, &m);
    };
  };
  auto create_location = [](std::function<void(v1::Location&)> edit) {
    return [=](ServerTest& t) {
      v1::CreateLocationRequest r;
      *r.mutable_location() = Square("arena", "new", 4.0, 5.0, 0.5);
      edit(*r.mutable_location());
      v1::Location l;
      return t.locations->CreateLocation(ServerTest::Ctx().get(), r, &l);
    };
  };
  auto import_locations = [](std::string geojson) {
    return [=](ServerTest& t) {
      v1::ImportLocationsRequest r;
      r.set_map("arena");
      r.set_geojson(geojson);
      v1::ImportLocationsResponse out;
      return t.locations->ImportLocations(ServerTest::Ctx().get(), r, &out);
    };
  };
  const std::string good_yaml =
      "resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const std::string feature_ok =
      R"({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[4, 5], [4.5, 5], [4.5, 5.5], [4, 5.5]]]}, "properties": {"name": "ok one"}})";
  const std::string feature_bad =
      R"({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[4, 4], [5, 5], [5, 4], [4, 5]]]}, "properties": {"name": "bow tie"}})";
  using C = grpc::StatusCode;
  return {
      {"map with empty name", C::INVALID_ARGUMENT, import_with("", "", "")},
      {"map named like an id", C::INVALID_ARGUMENT, import_with("map-7", "", "")},
      {"map YAML missing resolution", C::INVALID_ARGUMENT,
       import_with("m", "origin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n", "")},
      {"map resolution <= 0", C::INVALID_ARGUMENT,
       import_with(
           "m", "resolution: -0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
           "")},
      {"map resolution NaN", C::INVALID_ARGUMENT,
       import_with(
           "m", "resolution: .nan\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
           "")},
      {"map threshold outside [0, 1]", C::INVALID_ARGUMENT,
       import_with(
           "m", "resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 1.65\nfree_thresh: 0.196\n",
           "")},
      {"map free >= occupied", C::INVALID_ARGUMENT,
       import_with("m",
                   "resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.5\nfree_thresh: 0.6\n",
                   "")},
      {"map unsupported mode", C::INVALID_ARGUMENT,
       import_with("m", good_yaml + "mode: colour\n", "")},
      {"map image that does not decode", C::INVALID_ARGUMENT, import_with("m", "", "GIF89a..")},
      {"map image over the size limit", C::RESOURCE_EXHAUSTED,
       import_with("m", "", "P5\n5000 10\n255\n\x01\x02\x03")},
      {"map name taken", C::ALREADY_EXISTS, import_with("arena", "", "")},
      {"get unknown map", C::NOT_FOUND,
       [](ServerTest& t) {
         v1::GetMapRequest r;
         r.set_map("attic");
         v1::Map m;
         return t.maps->GetMap(ServerTest::Ctx().get(), r, &m);
       }},
      {"get map with no reference", C::INVALID_ARGUMENT,
       [](ServerTest& t) {
         v1::Map m;
         return t.maps->GetMap(ServerTest::Ctx().get(), {}, &m);
       }},
      {"list maps with negative page size", C::INVALID_ARGUMENT,
       [](ServerTest& t) {
         v1::ListMapsRequest r;
         r.set_page_size(-1);
         v1::ListMapsResponse out;
         return t.maps->ListMaps(ServerTest::Ctx().get(), r, &out);
       }},
      {"list maps with a forged page token", C::INVALID_ARGUMENT,
       [](ServerTest& t) {
         v1::ListMapsRequest r;
         r.set_page_token("drop table");
         v1::ListMapsResponse out;
         return t.maps->ListMaps(ServerTest::Ctx().get(), r, &out);
       }},
      {"delete map with locations, unforced", C::FAILED_PRECONDITION,
       [](ServerTest& t) {
         v1::DeleteMapRequest r;
         r.set_map("arena");
         v1::DeleteMapResponse out;
         return t.maps->DeleteMap(ServerTest::Ctx().get(), r, &out);
       }},
      {"delete unknown map", C::NOT_FOUND,
       [](ServerTest& t) {
         v1::DeleteMapRequest r;
         r.set_map("map-99");
         v1::DeleteMapResponse out;
         return t.maps->DeleteMap(ServerTest::Ctx().get(), r, &out);
       }},
      {"a level above 3 m", C::INVALID_ARGUMENT,
       create_location([](v1::Location& l) { l.add_levels()->set_height_m(3.2); })},
      {"a level below the floor", C::INVALID_ARGUMENT,
       create_location([](v1::Location& l) { l.add_levels()->set_height_m(-0.1); })},
      {"two levels at one height", C::INVALID_ARGUMENT, create_location([](v1::Location& l) {
         l.add_levels()->set_height_m(0.5);
         l.add_levels()->set_height_m(0.5);
       })},
      {"a level's outline outside its location", C::INVALID_ARGUMENT,
       create_location([](v1::Location& l) {
         auto* level = l.add_levels();
         level->set_height_m(0.2);
         *level->mutable_polygon() = l.polygon();
         level->mutable_polygon(1)->set_x(4.8);
       })},
      {"a level's open side that is not an edge", C::INVALID_ARGUMENT,
       create_location([](v1::Location& l) {
         auto* level = l.add_levels();
         level->set_height_m(0.2);
         level->add_open_sides(4);
       })},
      {"GeoJSON with a level above 3 m", C::INVALID_ARGUMENT,
       import_locations(
           R"({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[4, 5], [4.5, 5], [4.5, 5.5], [4, 5.5]]]}, "properties": {"name": "tall", "levels": [{"height_m": 0.4}, {"height_m": 3.5}]}}]})")},
      {"polygon with 2 vertices", C::INVALID_ARGUMENT, create_location([](v1::Location& l) {
         l.mutable_polygon()->RemoveLast();
         l.mutable_polygon()->RemoveLast();
       })},
      {"polygon with NaN", C::INVALID_ARGUMENT,
       create_location([](v1::Location& l) { l.mutable_polygon(1)->set_x(std::nan("")); })},
      {"self-intersecting polygon", C::INVALID_ARGUMENT,
       create_location([](v1::Location& l) { l.mutable_polygon()->SwapElements(1, 2); })},
      {"polygon outside the map", C::INVALID_ARGUMENT,
       create_location([](v1::Location& l) { l.mutable_polygon(2)->set_x(12.0); })},
      {"zero-area polygon", C::INVALID_ARGUMENT, create_location([](v1::Location& l) {
         for (auto& p : *l.mutable_polygon()) p.set_y(5.0);
       })},
      {"location name taken on the map", C::ALREADY_EXISTS,
       create_location([](v1::Location& l) { l.set_name("bar"); })},
      {"location on an unknown map", C::NOT_FOUND,
       create_location([](v1::Location& l) { l.set_map_id("attic"); })},
      {"prior with no category", C::INVALID_ARGUMENT, create_location([](v1::Location& l) {
         (*l.mutable_priors())["cup"] = v1::PRIOR_CATEGORY_UNSPECIFIED;
       })},
      {"negative height", C::INVALID_ARGUMENT,
       create_location([](v1::Location& l) { l.set_height_m(-1); })},
      {"GeoJSON with one bad feature", C::INVALID_ARGUMENT,
       import_locations(R"({"type": "FeatureCollection", "features": [)" + feature_ok + "," +
                        feature_bad + "]}")},
      {"GeoJSON with an unknown category word", C::INVALID_ARGUMENT,
       import_locations(
           R"({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[4, 5], [4.5, 5], [4.5, 5.5]]]}, "properties": {"name": "x", "priors": {"keys": "often"}}}]})")},
      {"GeoJSON that is not JSON", C::INVALID_ARGUMENT, import_locations("{feature")},
      {"GeoJSON naming an object's unknown category", C::INVALID_ARGUMENT,
       import_locations(R"({"type": "FeatureCollection", "features": [)" + feature_ok +
                        R"(], "objects": {"mum": {"categories": ["granny"]}}})")},
      {"GeoJSON feature named like an existing location", C::ALREADY_EXISTS,
       import_locations(
           R"({"type": "FeatureCollection", "features": [)" + feature_ok +
           R"(, {"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[5, 5], [5.5, 5], [5.5, 5.5]]]}, "properties": {"name": "bed", "priors": {"umbrella": "likely"}}}]})")},
      {"update unknown location", C::NOT_FOUND,
       [](ServerTest& t) {
         v1::UpdateLocationRequest r;
         r.mutable_location()->set_id("loc-99");
         v1::Location l;
         return t.locations->UpdateLocation(ServerTest::Ctx().get(), r, &l);
       }},
      {"update with an unknown mask path", C::INVALID_ARGUMENT,
       [](ServerTest& t) {
         v1::UpdateLocationRequest r;
         r.mutable_location()->set_id("loc-1");
         r.mutable_update_mask()->add_paths("colour");
         v1::Location l;
         return t.locations->UpdateLocation(ServerTest::Ctx().get(), r, &l);
       }},
      {"rename a location onto another's name", C::ALREADY_EXISTS,
       [](ServerTest& t) {
         v1::UpdateLocationRequest r;
         r.mutable_location()->set_id("loc-1");
         r.mutable_location()->set_name("kitchen table");
         r.mutable_update_mask()->add_paths("name");
         v1::Location l;
         return t.locations->UpdateLocation(ServerTest::Ctx().get(), r, &l);
       }},
      {"delete unknown location", C::NOT_FOUND,
       [](ServerTest& t) {
         v1::DeleteLocationRequest r;
         r.set_id("loc-42");
         v1::DeleteLocationResponse out;
         return t.locations->DeleteLocation(ServerTest::Ctx().get(), r, &out);
       }},
      {"object with a bad name", C::INVALID_ARGUMENT,
       [](ServerTest& t) {
         v1::CreateObjectRequest r;
         r.set_name("Glasses!");
         v1::Object o;
         return t.objects->CreateObject(ServerTest::Ctx().get(), r, &o);
       }},
      {"object name taken", C::ALREADY_EXISTS,
       [](ServerTest& t) {
         v1::CreateObjectRequest r;
         r.set_name("glasses");
         v1::Object o;
         return t.objects->CreateObject(ServerTest::Ctx().get(), r, &o);
       }},
      {"object with an unknown category", C::INVALID_ARGUMENT,
       [](ServerTest& t) {
         v1::CreateObjectRequest r;
         r.set_name("spoon");
         r.add_categories("mug");
         r.add_categories("spoon");
         v1::Object o;
         return t.objects->CreateObject(ServerTest::Ctx().get(), r, &o);
       }},
      {"object with a category named twice", C::INVALID_ARGUMENT,
       [](ServerTest& t) {
         v1::CreateObjectRequest r;
         r.set_name("slippers");
         r.add_categories("shoes");
         r.add_categories("shoes");
         v1::Object o;
         return t.objects->CreateObject(ServerTest::Ctx().get(), r, &o);
       }},
      {"categories of an unknown object", C::NOT_FOUND,
       [](ServerTest& t) {
         v1::SetObjectCategoriesRequest r;
         r.set_object("umbrella");
         r.add_categories("bottle");
         v1::Object o;
         return t.objects->SetObjectCategories(ServerTest::Ctx().get(), r, &o);
       }},
      {"categories naming no object", C::INVALID_ARGUMENT,
       [](ServerTest& t) {
         v1::SetObjectCategoriesRequest r;
         r.add_categories("bottle");
         v1::Object o;
         return t.objects->SetObjectCategories(ServerTest::Ctx().get(), r, &o);
       }},
      {"an unknown category for an object", C::INVALID_ARGUMENT,
       [](ServerTest& t) {
         v1::SetObjectCategoriesRequest r;
         r.set_object("keys");
         r.add_categories("Mug");
         v1::Object o;
         return t.objects->SetObjectCategories(ServerTest::Ctx().get(), r, &o);
       }},
      {"prior for an unknown object", C::NOT_FOUND,
       [](ServerTest& t) {
         v1::SetPriorRequest r;
         r.set_location_id("loc-1");
         r.set_object("umbrella");
         r.set_category(v1::LIKELY);
         v1::Prior p;
         return t.objects->SetPrior(ServerTest::Ctx().get(), r, &p);
       }},
      {"prior on an unknown location", C::NOT_FOUND,
       [](ServerTest& t) {
         v1::SetPriorRequest r;
         r.set_location_id("loc-77");
         r.set_object("keys");
         r.set_category(v1::LIKELY);
         v1::Prior p;
         return t.objects->SetPrior(ServerTest::Ctx().get(), r, &p);
       }},
      {"prior with an out-of-range category", C::INVALID_ARGUMENT,
       [](ServerTest& t) {
         v1::SetPriorRequest r;
         r.set_location_id("loc-1");
         r.set_object("keys");
         r.set_category(static_cast<v1::PriorCategory>(99));
         v1::Prior p;
         return t.objects->SetPrior(ServerTest::Ctx().get(), r, &p);
       }},
      {"delete an object that priors name, unforced", C::FAILED_PRECONDITION,
       [](ServerTest& t) {
         v1::DeleteObjectRequest r;
         r.set_object("keys");
         v1::DeleteObjectResponse out;
         return t.objects->DeleteObject(ServerTest::Ctx().get(), r, &out);
       }},
      {"priors of an unknown object", C::NOT_FOUND,
       [](ServerTest& t) {
         v1::GetPriorsRequest r;
         r.set_object("umbrella");
         v1::GetPriorsResponse out;
         return t.objects->GetPriors(ServerTest::Ctx().get(), r, &out);
       }},
  };
}

TEST_F(CatalogueServiceTest, BadRequestsGetTheirCodeAndChangeNothing) {
  ImportArena();
  const std::string before = Snapshot(*this);
  const auto cases = BadRequests();
  ASSERT_GE(cases.size(), 20u);
  for (const auto& c : cases) {
    const grpc::Status status = c.call(*this);
    EXPECT_EQ(status.error_code(), c.expected) << c.what << ": " << status.error_message();
    EXPECT_FALSE(status.error_message().empty()) << c.what;
    EXPECT_EQ(Snapshot(*this), before) << c.what << " changed what is stored";
  }
}

TEST_F(CatalogueServiceTest, BadFeatureMessageNamesTheFeature) {
  ImportArena();
  const auto cases = BadRequests();
  const auto it = std::find_if(cases.begin(), cases.end(), [](const BadRequest& c) {
    return c.what == "GeoJSON with one bad feature";
  });
  ASSERT_NE(it, cases.end());
  const grpc::Status status = it->call(*this);
  EXPECT_NE(status.error_message().find("feature 1 ('bow tie')"), std::string::npos)
      << status.error_message();
}

TEST_F(CatalogueServiceTest, ObjectsNameTheCategoriesTheyAreFoundAs) {
  ImportArena();
  v1::CreateObjectRequest create;
  create.set_name("mum");
  create.add_categories("person");
  v1::Object mum;
  ASSERT_TRUE(objects->CreateObject(Ctx().get(), create, &mum).ok());
  EXPECT_EQ(std::vector<std::string>(mum.categories().begin(), mum.categories().end()),
            std::vector<std::string>{"person"});
  v1::SetObjectCategoriesRequest set;
  set.set_object("keys");
  set.add_categories("box");
  set.add_categories("bottle");
  v1::Object keys;
  ASSERT_TRUE(objects->SetObjectCategories(Ctx().get(), set, &keys).ok());
  EXPECT_EQ(keys.name(), "keys");
  v1::ListObjectsResponse listed;
  ASSERT_TRUE(objects->ListObjects(Ctx().get(), {}, &listed).ok());
  std::map<std::string, std::vector<std::string>> categories;
  for (const auto& o : listed.objects()) {
    categories[o.name()].assign(o.categories().begin(), o.categories().end());
  }
  EXPECT_EQ(categories["keys"], (std::vector<std::string>{"box", "bottle"}));  // in the order given
  EXPECT_EQ(categories["mum"], std::vector<std::string>{"person"});
  EXPECT_TRUE(categories["glasses"].empty());
  set.clear_categories();  // an empty list clears them
  ASSERT_TRUE(objects->SetObjectCategories(Ctx().get(), set, &keys).ok());
  EXPECT_EQ(keys.categories_size(), 0);
  // An unknown word is refused with the words that are known.
  set.add_categories("glasses");
  const grpc::Status refused = objects->SetObjectCategories(Ctx().get(), set, &keys);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(refused.error_message().find("unknown category 'glasses' (known: mug, shoes, person"),
            std::string::npos)
      << refused.error_message();
}

TEST_F(CatalogueServiceTest, AnImportSetsObjectsCategoriesAndTheExportKeepsThem) {
  ImportArena();
  v1::ImportLocationsRequest request;
  request.set_map("arena");
  request.set_replace_existing(true);
  std::string geojson = ReadFile(ReferenceData("arena.geojson"));
  geojson.insert(geojson.rfind('}'), R"(, "objects": {"cup": {"categories": ["mug"]},
      "mum": {"categories": ["person"]}})");
  request.set_geojson(geojson);
  v1::ImportLocationsResponse imported;
  ASSERT_TRUE(locations->ImportLocations(Ctx().get(), request, &imported).ok());
  EXPECT_EQ(std::vector<std::string>(imported.created_objects().begin(),
                                     imported.created_objects().end()),
            std::vector<std::string>{"mum"});
  v1::ListObjectsResponse listed;
  ASSERT_TRUE(objects->ListObjects(Ctx().get(), {}, &listed).ok());
  std::map<std::string, std::string> categories;
  for (const auto& o : listed.objects()) categories[o.name()] = o.DebugString();
  EXPECT_NE(categories["cup"].find("categories: \"mug\""), std::string::npos);
  EXPECT_NE(categories["mum"].find("categories: \"person\""), std::string::npos);
  // The export names the categories of the objects its priors name (the cup; mum has none).
  v1::ExportLocationsRequest e;
  e.set_map("arena");
  v1::ExportLocationsResponse exported;
  ASSERT_TRUE(locations->ExportLocations(Ctx().get(), e, &exported).ok());
  auto reread = maps::ParseObjectCategories(exported.geojson());
  ASSERT_TRUE(reread.ok());
  EXPECT_EQ(*reread, (maps::ObjectCategories{{"cup", {"mug"}}}));
}

TEST_F(CatalogueServiceTest, EverythingIsThereAfterARestart) {
  ImportArena();
  v1::CreateObjectRequest create;
  create.set_name("umbrella");
  create.add_categories("bottle");
  v1::Object umbrella;
  ASSERT_TRUE(objects->CreateObject(Ctx().get(), create, &umbrella).ok());
  const std::string before = Snapshot(*this);
  StopServer();
  StartServer();
  EXPECT_EQ(Snapshot(*this), before);
}

TEST_F(CatalogueServiceTest, HealthServiceAnswersServing) {
  auto health = grpc::health::v1::Health::NewStub(channel);
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  ASSERT_TRUE(health->Check(Ctx().get(), request, &response).ok());
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST_F(CatalogueServiceTest, ForcedMapDeleteRemovesItsLocations) {
  ImportArena();
  v1::DeleteMapRequest request;
  request.set_map("arena");
  request.set_force(true);
  v1::DeleteMapResponse response;
  ASSERT_TRUE(maps->DeleteMap(Ctx().get(), request, &response).ok());
  EXPECT_EQ(response.deleted_locations(), 5u);
  v1::GetPriorsResponse priors;
  ASSERT_TRUE(objects->GetPriors(Ctx().get(), {}, &priors).ok());
  EXPECT_EQ(priors.priors_size(), 0);
}

// A FeatureCollection of `count` small squares on the arena (10 x 8 m), names "box <i>".
std::string ManySquares(int count) {
  nlohmann::json features = nlohmann::json::array();
  for (int i = 0; i < count; ++i) {
    const double x = 0.5 + (i % 80) * 0.1, y = 0.5 + (i / 80 % 60) * 0.1;
    nlohmann::json ring = {{x, y}, {x + 0.05, y}, {x + 0.05, y + 0.05}, {x, y + 0.05}, {x, y}};
    features.push_back({{"type", "Feature"},
                        {"properties", {{"name", "box " + std::to_string(i)}, {"height_m", 0.5}}},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", {ring}}}}});
  }
  return nlohmann::json{{"type", "FeatureCollection"}, {"features", features}}.dump();
}

// The server stops an import its client no longer waits for, and stores none of it.
TEST_F(CatalogueServiceTest, AnImportPastItsDeadlineStoresNothing) {
  v1::Map map;
  ASSERT_TRUE(maps->ImportMap(Ctx().get(), ArenaImport(), &map).ok());
  v1::ImportLocationsRequest request;
  request.set_map("arena");
  request.set_geojson(ManySquares(4000));
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(5));
  v1::ImportLocationsResponse response;
  ASSERT_EQ(locations->ImportLocations(&ctx, request, &response).error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
  // Let the handler finish whatever it would still do, then look.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  v1::GetMapRequest get;
  get.set_map("arena");
  ASSERT_TRUE(maps->GetMap(Ctx().get(), get, &map).ok());
  EXPECT_EQ(map.location_count(), 0u);
}

TEST_F(CatalogueServiceTest, APolygonOverTheVertexLimitIsRefusedByName) {
  v1::Map map;
  ASSERT_TRUE(maps->ImportMap(Ctx().get(), ArenaImport(), &map).ok());
  nlohmann::json ring = nlohmann::json::array();
  for (int i = 0; i <= 100'000; ++i) {
    const double a = 2 * M_PI * i / 100'000;
    ring.push_back({5 + std::cos(a), 4 + std::sin(a)});
  }
  const nlohmann::json collection = {
      {"type", "FeatureCollection"},
      {"features",
       {{{"type", "Feature"},
         {"properties", {{"name", "round table"}}},
         {"geometry", {{"type", "Polygon"}, {"coordinates", {ring}}}}}}}};
  v1::ImportLocationsRequest request;
  request.set_map("arena");
  request.set_geojson(collection.dump());
  v1::ImportLocationsResponse response;
  const grpc::Status status = locations->ImportLocations(Ctx().get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("at most 10000 vertices"), std::string::npos)
      << status.error_message();
}

}  // namespace
}  // namespace seekd::testing

namespace seekd::testing {
namespace {

// gRPC would share a taken port silently (SO_REUSEPORT); seekd must refuse to start instead.
TEST_F(CatalogueServiceTest, SecondServerOnTheSamePortFailsToStart) {
  server::ServerOptions options;
  options.listen = "127.0.0.1:" + std::to_string(server->port());
  options.db_path = dir.path() / "other.db";
  auto second = server::Server::Start(options);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(second.status().message().find("cannot listen"), std::string::npos);
}

}  // namespace
}  // namespace seekd::testing
