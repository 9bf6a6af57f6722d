// GeoJSON location import on a 10 x 8 m map, and the export of what it accepts: what is
// accepted must export and import back to the same number of locations.
#include <cstdint>
#include <string_view>

#include "seekd/maps/geojson.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  seekd::maps::GridInfo grid;
  grid.resolution = 0.05;
  grid.width = 200;
  grid.height = 160;
  auto specs = seekd::maps::ParseLocationsGeoJson(text, &grid);
  if (!specs.ok()) return 0;
  const std::string again = seekd::maps::WriteLocationsGeoJson("fuzz", *specs);
  auto reread = seekd::maps::ParseLocationsGeoJson(again, &grid);
  if (!reread.ok() || reread->size() != specs->size()) __builtin_trap();
  return 0;
}
