#include "seekd/maps/geojson.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "seekd/core/names.hpp"

namespace seekd::maps {
namespace {

using nlohmann::json;

// An object's "type" member when it is a string, "" otherwise (json::value would throw on a
// number or null there, and an exception must not reach the caller).
std::string TypeOf(const json& object) {
  if (!object.is_object()) return "";
  const auto type = object.find("type");
  return type != object.end() && type->is_string() ? type->get<std::string>() : "";
}

// {object: category} into `out`; `field` names the member in errors.
Status ParsePriors(const json& priors, const std::string& field,
                   std::map<std::string, PriorCategory>& out) {
  if (!priors.is_object()) {
    return Status::InvalidArgument(field + " must be an object {object: category}");
  }
  for (const auto& [object, category] : priors.items()) {
    if (!category.is_string()) {
      return Status::InvalidArgument("prior for '" + object + "' must be a category word");
    }
    const auto c = ParsePriorCategory(category.get<std::string>());
    if (!c) {
      return Status::InvalidArgument("prior for '" + object + "' has unknown category '" +
                                     category.get<std::string>() +
                                     "' (use guaranteed, likely, unlikely or impossible)");
    }
    out[object] = *c;
  }
  return Status::Ok();
}

// [x, y] number pairs.
Status ParsePositions(const json& ring, Polygon& polygon) {
  for (const auto& position : ring) {
    if (!position.is_array() || position.size() < 2 || !position[0].is_number() ||
        !position[1].is_number()) {
      return Status::InvalidArgument("Polygon positions must be [x, y] number pairs");
    }
    polygon.emplace_back(position[0].get<double>(), position[1].get<double>());
  }
  return Status::Ok();
}

// A list of edge numbers.
Status ParseSides(const json& sides, std::vector<int>& out) {
  if (!sides.is_array()) return Status::InvalidArgument("open_sides must be a list of edges");
  for (const auto& side : sides) {
    if (!side.is_number_integer()) {
      return Status::InvalidArgument(
          "open_sides must be whole edge numbers (edge i runs from "
          "vertex i to vertex i + 1)");
    }
    out.push_back(side.get<int>());
  }
  return Status::Ok();
}

Result<LevelSpec> ParseLevel(const json& level) {
  if (!level.is_object()) return Status::InvalidArgument("must be an object with a height_m");
  const auto height = level.find("height_m");
  if (height == level.end() || !height->is_number()) {
    return Status::InvalidArgument("height_m must be a number");
  }
  LevelSpec out;
  out.height_m = height->get<double>();
  if (const auto polygon = level.find("polygon"); polygon != level.end()) {
    if (!polygon->is_array() || polygon->size() > kMaxPolygonVertices) {
      return Status::InvalidArgument("polygon must be a list of at most " +
                                     std::to_string(kMaxPolygonVertices) + " [x, y] positions");
    }
    SEEKD_RETURN_IF_ERROR(ParsePositions(*polygon, out.polygon).WithPrefix("polygon"));
    out.polygon = Normalised(std::move(out.polygon));
  }
  if (const auto sides = level.find("open_sides"); sides != level.end()) {
    SEEKD_RETURN_IF_ERROR(ParseSides(*sides, out.open_sides));
  }
  if (const auto priors = level.find("priors"); priors != level.end()) {
    SEEKD_RETURN_IF_ERROR(ParsePriors(*priors, "priors", out.priors));
  }
  return out;
}

Result<std::vector<LevelSpec>> ParseLevels(const json& levels) {
  if (!levels.is_array()) return Status::InvalidArgument("levels must be a list of levels");
  if (levels.size() > kMaxLevels) {
    return Status::InvalidArgument("levels: at most " + std::to_string(kMaxLevels) +
                                   " levels, got " + std::to_string(levels.size()));
  }
  std::vector<LevelSpec> out;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    auto level = ParseLevel(levels[i]);
    if (!level.ok()) return level.status().WithPrefix("levels[" + std::to_string(i) + "]");
    out.push_back(std::move(level).value());
  }
  return out;
}

nlohmann::ordered_json PriorsJson(const std::map<std::string, PriorCategory>& priors) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [object, category] : priors) out[object] = ToString(category);
  return out;
}

nlohmann::ordered_json LevelsJson(const std::vector<LevelSpec>& levels) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& level : levels) {
    nlohmann::ordered_json entry = {{"height_m", level.height_m}};
    if (!level.polygon.empty()) {
      entry["polygon"] = nlohmann::ordered_json::array();
      for (const auto& v : level.polygon) entry["polygon"].push_back({v.x(), v.y()});
    }
    if (!level.open_sides.empty()) entry["open_sides"] = level.open_sides;
    if (!level.priors.empty()) entry["priors"] = PriorsJson(level.priors);
    out.push_back(std::move(entry));
  }
  return out;
}

// The name, the height, the priors and the levels of a Feature's properties.
Status ParseProperties(const json& props, LocationSpec& spec) {
  const auto name = props.find("name");
  if (name == props.end() || !name->is_string()) {
    return Status::InvalidArgument("properties.name must be a string");
  }
  spec.name = name->get<std::string>();

  if (const auto h = props.find("height_m"); h != props.end() && !h->is_null()) {
    if (!h->is_number()) return Status::InvalidArgument("properties.height_m must be a number");
    spec.height_m = h->get<double>();
  }
  if (const auto priors = props.find("priors"); priors != props.end() && !priors->is_null()) {
    SEEKD_RETURN_IF_ERROR(ParsePriors(*priors, "properties.priors", spec.priors));
  }
  if (const auto levels = props.find("levels"); levels != props.end() && !levels->is_null()) {
    SEEKD_ASSIGN_OR_RETURN(spec.levels, ParseLevels(*levels));
  }
  return Status::Ok();
}

// The outer ring of a Feature's Polygon geometry.
Result<Polygon> ParsePolygon(const json& feature) {
  const auto geometry = feature.find("geometry");
  if (geometry == feature.end() || !geometry->is_object()) {
    return Status::InvalidArgument("has no geometry");
  }
  if (const std::string type = TypeOf(*geometry); type != "Polygon") {
    return Status::InvalidArgument("geometry must be a Polygon, got '" +
                                   (type.empty() ? std::string("none") : type) + "'");
  }
  const auto coords = geometry->find("coordinates");
  if (coords == geometry->end() || !coords->is_array() || coords->empty()) {
    return Status::InvalidArgument("Polygon has no coordinates");
  }
  if (coords->size() > 1) {
    return Status::InvalidArgument("Polygon has holes; only an outer ring is supported");
  }
  const json& ring = (*coords)[0];
  if (!ring.is_array()) return Status::InvalidArgument("Polygon ring must be an array");
  if (ring.size() > kMaxPolygonVertices + 1) {  // + 1: the ring repeats its first position
    return Status::InvalidArgument("Polygon ring has " + std::to_string(ring.size()) +
                                   " positions; at most " + std::to_string(kMaxPolygonVertices) +
                                   " vertices are accepted");
  }
  Polygon polygon;
  SEEKD_RETURN_IF_ERROR(ParsePositions(ring, polygon));
  return polygon;
}

Result<LocationSpec> ParseFeature(const json& feature) {
  if (!feature.is_object() || TypeOf(feature) != "Feature") {
    return Status::InvalidArgument("is not a GeoJSON Feature object");
  }
  const auto props = feature.find("properties");
  if (props == feature.end() || !props->is_object()) {
    return Status::InvalidArgument("has no properties object (it needs at least a name)");
  }
  LocationSpec spec;
  SEEKD_RETURN_IF_ERROR(ParseProperties(*props, spec));
  SEEKD_ASSIGN_OR_RETURN(Polygon polygon, ParsePolygon(feature));
  spec.polygon = Normalised(std::move(polygon));
  NormaliseLevels(spec);
  return spec;
}

// A level's outline lies inside (or on) the location's.
Status CheckInside(const Polygon& level, const Polygon& location) {
  for (std::size_t i = 0; i < level.size(); ++i) {
    const Eigen::Vector2d& v = level[i];
    if (ContainsEvenOdd(location, v) || PointPolygonDistance(location, v) < 1e-6) continue;
    return Status::InvalidArgument("polygon vertex " + std::to_string(i) + " (" +
                                   std::to_string(v.x()) + ", " + std::to_string(v.y()) +
                                   ") lies outside the location's outline");
  }
  return Status::Ok();
}

Status ValidateLevel(const LevelSpec& level, const LocationSpec& spec, const GridInfo* grid) {
  if (!std::isfinite(level.height_m) || level.height_m < 0 || level.height_m > kMaxLevelHeightM) {
    return Status::InvalidArgument("height_m " + std::to_string(level.height_m) +
                                   " must be a number of metres in [0, 3]");
  }
  if (!level.polygon.empty()) {
    SEEKD_RETURN_IF_ERROR(ValidatePolygon(level.polygon, grid).WithPrefix("polygon"));
    SEEKD_RETURN_IF_ERROR(CheckInside(level.polygon, spec.polygon));
  }
  const int edges = static_cast<int>((level.polygon.empty() ? spec.polygon : level.polygon).size());
  std::set<int> sides;
  for (const int side : level.open_sides) {
    if (side < 0 || side >= edges) {
      return Status::InvalidArgument("open_sides: " + std::to_string(side) +
                                     " is not an edge of its outline (0 to " +
                                     std::to_string(edges - 1) + ")");
    }
    if (!sides.insert(side).second) {
      return Status::InvalidArgument("open_sides names edge " + std::to_string(side) + " twice");
    }
  }
  for (const auto& [object, category] : level.priors) {
    SEEKD_RETURN_IF_ERROR(ValidateObjectName(object));
  }
  return Status::Ok();
}

Status ValidateLevels(const LocationSpec& spec, const GridInfo* grid) {
  if (spec.levels.size() > kMaxLevels) {
    return Status::InvalidArgument("at most " + std::to_string(kMaxLevels) + " levels, got " +
                                   std::to_string(spec.levels.size()));
  }
  for (std::size_t i = 0; i < spec.levels.size(); ++i) {
    const std::string where = "levels[" + std::to_string(i) + "]";
    SEEKD_RETURN_IF_ERROR(ValidateLevel(spec.levels[i], spec, grid).WithPrefix(where));
    for (std::size_t j = 0; j < i; ++j) {
      if (spec.levels[j].height_m != spec.levels[i].height_m) continue;
      return Status::InvalidArgument("levels[" + std::to_string(j) + "] and " + where +
                                     " are both at " + std::to_string(spec.levels[i].height_m) +
                                     " m; each level needs a height of its own");
    }
  }
  return Status::Ok();
}

}  // namespace

void NormaliseLevels(LocationSpec& spec) {
  if (spec.levels.empty()) return;
  std::stable_sort(spec.levels.begin(), spec.levels.end(),
                   [](const LevelSpec& a, const LevelSpec& b) { return a.height_m < b.height_m; });
  spec.height_m = spec.levels.back().height_m;
}

namespace {

PriorCategory Find(const std::map<std::string, PriorCategory>& priors, const std::string& object) {
  const auto it = priors.find(object);
  return it == priors.end() ? PriorCategory::kUnlikely : it->second;
}

}  // namespace

PriorCategory PriorOnLevel(const LocationSpec& spec, std::size_t level, const std::string& object) {
  const auto& own = spec.levels.at(level).priors;
  return Find(own.empty() ? spec.priors : own, object);
}

PriorCategory PriorOn(const LocationSpec& spec, const std::string& object) {
  const bool per_level = std::any_of(spec.levels.begin(), spec.levels.end(),
                                     [](const LevelSpec& l) { return !l.priors.empty(); });
  if (!per_level) return Find(spec.priors, object);
  PriorCategory best = PriorCategory::kImpossible;
  for (std::size_t i = 0; i < spec.levels.size(); ++i) {
    best = std::max(best, PriorOnLevel(spec, i, object));
  }
  return best;
}

std::vector<std::size_t> LevelsMostLikelyFirst(const LocationSpec& spec,
                                               const std::vector<std::string>& objects) {
  std::vector<std::pair<PriorCategory, std::size_t>> ranked;
  for (std::size_t i = 0; i < spec.levels.size(); ++i) {
    PriorCategory best = PriorCategory::kImpossible;
    for (const auto& object : objects) best = std::max(best, PriorOnLevel(spec, i, object));
    ranked.emplace_back(best, i);
  }
  // Most likely first; among equals the higher level (its larger index) first.
  std::sort(ranked.rbegin(), ranked.rend());
  std::vector<std::size_t> order;
  for (const auto& [category, i] : ranked) order.push_back(i);
  return order;
}

std::string WriteLevelsJson(const std::vector<LevelSpec>& levels) {
  return LevelsJson(levels).dump();
}

Result<std::vector<LevelSpec>> ParseLevelsJson(std::string_view text) {
  const json root = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) return Status::InvalidArgument("levels do not parse as JSON");
  return ParseLevels(root);
}

Status ValidateLocationSpec(const LocationSpec& spec, const GridInfo* grid) {
  SEEKD_RETURN_IF_ERROR(ValidateDisplayName(spec.name, "location name"));
  // With levels, height_m is the highest level's, checked with the levels.
  if (spec.levels.empty() &&
      (!std::isfinite(spec.height_m) || spec.height_m < 0 || spec.height_m > 10)) {
    return Status::InvalidArgument("height_m must be a finite number of metres in [0, 10]");
  }
  for (const auto& [object, category] : spec.priors) {
    SEEKD_RETURN_IF_ERROR(ValidateObjectName(object));
  }
  SEEKD_RETURN_IF_ERROR(ValidatePolygon(spec.polygon, grid));
  return ValidateLevels(spec, grid);
}

Result<std::vector<LocationSpec>> ParseLocationsGeoJson(std::string_view text, const GridInfo* grid,
                                                        const StopRequested& stop) {
  const json root = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) return Status::InvalidArgument("GeoJSON does not parse as JSON");
  if (!root.is_object() || TypeOf(root) != "FeatureCollection") {
    return Status::InvalidArgument("GeoJSON must be a FeatureCollection");
  }
  const auto features = root.find("features");
  if (features == root.end() || !features->is_array()) {
    return Status::InvalidArgument("GeoJSON FeatureCollection has no features array");
  }
  std::vector<LocationSpec> specs;
  std::set<std::string> names;
  for (size_t i = 0; i < features->size(); ++i) {
    if (stop && stop()) {
      return Status(StatusCode::kCancelled, "import stopped at feature " + std::to_string(i) +
                                                ": the call was cancelled or its deadline passed");
    }
    const json& f = (*features)[i];
    std::string label = "feature " + std::to_string(i);
    if (f.is_object() && f.contains("properties") && f["properties"].is_object() &&
        f["properties"].contains("name") && f["properties"]["name"].is_string()) {
      label += " ('" + f["properties"]["name"].get<std::string>() + "')";
    }
    auto spec = ParseFeature(f);
    if (!spec.ok()) return spec.status().WithPrefix(label);
    if (Status s = ValidateLocationSpec(*spec, grid); !s.ok()) return s.WithPrefix(label);
    if (!names.insert(spec->name).second) {
      return Status::InvalidArgument(label + ": name is used by an earlier feature");
    }
    specs.push_back(std::move(spec).value());
  }
  return specs;
}

Result<ObjectCategories> ParseObjectCategories(std::string_view text) {
  const json root = json::parse(text, nullptr, /*allow_exceptions=*/false);
  ObjectCategories out;
  if (!root.is_object() || !root.contains("objects")) return out;
  const json& objects = root["objects"];
  if (!objects.is_object()) {
    return Status::InvalidArgument("objects must be an object {name: {categories: [...]}}");
  }
  for (const auto& [name, entry] : objects.items()) {
    const std::string where = "objects." + name;
    SEEKD_RETURN_IF_ERROR(ValidateObjectName(name).WithPrefix(where));
    const auto categories = entry.is_object() ? entry.find("categories") : entry.end();
    if (!entry.is_object() || categories == entry.end() || !categories->is_array()) {
      return Status::InvalidArgument(where + " needs categories: a list of words");
    }
    for (const auto& c : *categories) {
      if (!c.is_string()) return Status::InvalidArgument(where + ": a category is not a word");
      out[name].push_back(c.get<std::string>());
    }
  }
  return out;
}

std::string WriteLocationsGeoJson(std::string_view map_name, const std::vector<LocationSpec>& specs,
                                  const ObjectCategories& categories) {
  nlohmann::ordered_json root;
  root["type"] = "FeatureCollection";
  root["map"] = std::string(map_name);
  root["features"] = nlohmann::ordered_json::array();
  for (const auto& spec : specs) {
    nlohmann::ordered_json ring = nlohmann::ordered_json::array();
    for (const auto& v : spec.polygon) ring.push_back({v.x(), v.y()});
    if (!spec.polygon.empty()) ring.push_back({spec.polygon.front().x(), spec.polygon.front().y()});
    nlohmann::ordered_json feature;
    feature["type"] = "Feature";
    feature["geometry"] = {{"type", "Polygon"},
                           {"coordinates", nlohmann::ordered_json::array({ring})}};
    feature["properties"] = {
        {"name", spec.name}, {"height_m", spec.height_m}, {"priors", PriorsJson(spec.priors)}};
    if (!spec.levels.empty()) feature["properties"]["levels"] = LevelsJson(spec.levels);
    root["features"].push_back(std::move(feature));
  }
  if (!categories.empty()) {
    root["objects"] = nlohmann::ordered_json::object();
    for (const auto& [object, words] : categories)
      root["objects"][object] = {{"categories", words}};
  }
  return root.dump(1) + "\n";
}

}  // namespace seekd::maps
