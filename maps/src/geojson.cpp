#include "seekd/maps/geojson.hpp"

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

// The name, the height and the priors of a Feature's properties.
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
    if (!priors->is_object()) {
      return Status::InvalidArgument("properties.priors must be an object {object: category}");
    }
    for (const auto& [object, category] : priors->items()) {
      if (!category.is_string()) {
        return Status::InvalidArgument("prior for '" + object + "' must be a category word");
      }
      const auto c = ParsePriorCategory(category.get<std::string>());
      if (!c) {
        return Status::InvalidArgument("prior for '" + object + "' has unknown category '" +
                                       category.get<std::string>() +
                                       "' (use guaranteed, likely, unlikely or impossible)");
      }
      spec.priors[object] = *c;
    }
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
  for (const auto& position : ring) {
    if (!position.is_array() || position.size() < 2 || !position[0].is_number() ||
        !position[1].is_number()) {
      return Status::InvalidArgument("Polygon positions must be [x, y] number pairs");
    }
    polygon.emplace_back(position[0].get<double>(), position[1].get<double>());
  }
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
  return spec;
}

}  // namespace

Status ValidateLocationSpec(const LocationSpec& spec, const GridInfo* grid) {
  SEEKD_RETURN_IF_ERROR(ValidateDisplayName(spec.name, "location name"));
  if (!std::isfinite(spec.height_m) || spec.height_m < 0 || spec.height_m > 10) {
    return Status::InvalidArgument("height_m must be a finite number of metres in [0, 10]");
  }
  for (const auto& [object, category] : spec.priors) {
    SEEKD_RETURN_IF_ERROR(ValidateObjectName(object));
  }
  return ValidatePolygon(spec.polygon, grid);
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
    nlohmann::ordered_json priors = nlohmann::ordered_json::object();
    for (const auto& [object, category] : spec.priors) priors[object] = ToString(category);
    nlohmann::ordered_json feature;
    feature["type"] = "Feature";
    feature["geometry"] = {{"type", "Polygon"},
                           {"coordinates", nlohmann::ordered_json::array({ring})}};
    feature["properties"] = {{"name", spec.name}, {"height_m", spec.height_m}, {"priors", priors}};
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
