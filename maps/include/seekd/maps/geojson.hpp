#pragma once
// Furniture annotations as GeoJSON: a FeatureCollection of Polygon features whose properties
// are {"name": str, "height_m": number, "priors": {object: category}}, coordinates in metres
// in the map frame.

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/prior.hpp"
#include "seekd/core/status.hpp"
#include "seekd/maps/polygon.hpp"

namespace seekd::maps {

struct LocationSpec {
  std::string name;
  Polygon polygon;                              // normalised: not closed
  double height_m = 0;                          // m
  std::map<std::string, PriorCategory> priors;  // object name -> category

  bool operator==(const LocationSpec&) const = default;
};

// Checks one location: its name, polygon (on `grid` when given), height and priors.
[[nodiscard]] Status ValidateLocationSpec(const LocationSpec& spec, const GridInfo* grid);

// Asked between features: true stops the parse (the caller has gone or its deadline passed).
using StopRequested = std::function<bool()>;

// Parses and validates every feature. INVALID_ARGUMENT naming the first bad feature by index
// and name ("feature 2 ('bar'): polygon is self-intersecting ...") or a duplicate name;
// CANCELLED as soon as `stop` says so.
[[nodiscard]] Result<std::vector<LocationSpec>> ParseLocationsGeoJson(
    std::string_view text, const GridInfo* grid, const StopRequested& stop = {});

// The objects' categories a FeatureCollection may carry beside its features, as a member of its
// own: "objects": {"mum": {"categories": ["person"]}}. Empty without one. INVALID_ARGUMENT
// naming the object for a bad object name or categories that are not a list of strings (which
// words are categories is the caller's to check).
using ObjectCategories = std::map<std::string, std::vector<std::string>>;
[[nodiscard]] Result<ObjectCategories> ParseObjectCategories(std::string_view text);

// Writes a FeatureCollection that ParseLocationsGeoJson (and ParseObjectCategories) read back
// to equal specs (and categories).
std::string WriteLocationsGeoJson(std::string_view map_name,
                                  const std::vector<LocationSpec>& specs,
                                  const ObjectCategories& categories = {});

}  // namespace seekd::maps
