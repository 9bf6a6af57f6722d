#pragma once
// Furniture annotations as GeoJSON: a FeatureCollection of Polygon features whose properties
// are {"name": str, "height_m": number, "priors": {object: category}, "levels": [level]},
// coordinates in metres in the map frame. A level is {"height_m": number, "polygon": [[x, y]],
// "open_sides": [edge], "priors": {object: category}}, all but its height optional.

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/prior.hpp"
#include "seekd/core/status.hpp"
#include "seekd/maps/polygon.hpp"

namespace seekd::maps {

// One surface of a location that has several (a bookcase's shelves, the cubby under a table).
struct LevelSpec {
  double height_m = 0;  // m above the floor, in [0, kMaxLevelHeightM]
  Polygon polygon;      // its own outline, inside the location's; empty: the location's
  // The edges of its outline (edge i: vertex i to vertex i + 1) a camera can look in through; a
  // closed edge is a wall up to the level above. Empty: every edge.
  std::vector<int> open_sides;
  std::map<std::string, PriorCategory> priors;  // empty: the location's

  bool operator==(const LevelSpec&) const = default;
};

inline constexpr double kMaxLevelHeightM = 3.0;
inline constexpr std::size_t kMaxLevels = 8;

struct LocationSpec {
  std::string name;
  Polygon polygon;                              // normalised: not closed
  double height_m = 0;                          // m; with levels, the highest level's
  std::map<std::string, PriorCategory> priors;  // object name -> category
  // Its surfaces, the lowest first; empty: one, at height_m.
  std::vector<LevelSpec> levels;

  bool operator==(const LocationSpec&) const = default;
};

// Puts the levels in order of height and, when there are any, height_m at the highest.
void NormaliseLevels(LocationSpec& spec);

// The category of `object` on level `level` (an index into spec.levels): the level's own prior,
// or the location's when the level has no priors of its own; unlikely when neither names it
// (not ruled out).
PriorCategory PriorOnLevel(const LocationSpec& spec, std::size_t level, const std::string& object);

// The category of `object` on the location: its own prior or, when any of its levels has priors
// of its own, the most likely of its levels' (PriorOnLevel); unlikely when none names it.
PriorCategory PriorOn(const LocationSpec& spec, const std::string& object);

// The indices of spec.levels in the order a robot should look at them for `objects`: the level
// most likely to hold one of them first (by PriorOnLevel), the higher first among equals.
std::vector<std::size_t> LevelsMostLikelyFirst(const LocationSpec& spec,
                                               const std::vector<std::string>& objects);

// Checks one location: its name, polygon (on `grid` when given), height, priors and levels
// (INVALID_ARGUMENT naming the level: a height outside [0, 3] m, two levels at one height, an
// outline that is not a valid polygon or leaves the location's, a side that is not an edge of
// it, more than kMaxLevels).
[[nodiscard]] Status ValidateLocationSpec(const LocationSpec& spec, const GridInfo* grid);

// The levels as the `levels` property holds them (and storage keeps them), and back.
// INVALID_ARGUMENT naming the level and the field for one that is not such a list.
std::string WriteLevelsJson(const std::vector<LevelSpec>& levels);
[[nodiscard]] Result<std::vector<LevelSpec>> ParseLevelsJson(std::string_view text);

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
