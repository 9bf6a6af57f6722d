#pragma once
// What the repositories store and return: plain domain types, no gRPC.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "seekd/core/prior.hpp"
#include "seekd/maps/geojson.hpp"
#include "seekd/maps/occupancy_grid.hpp"

namespace seekd::storage {

// Ids are "<kind>-<n>" with n the row id: "map-1", "loc-3", "obj-2".
std::string FormatId(std::string_view kind, std::int64_t row);
std::optional<std::int64_t> ParseId(std::string_view kind, std::string_view id);

struct MapRecord {
  std::string id;
  std::string name;
  maps::MapYaml yaml;
  maps::GridInfo info;
  maps::CellCounts counts;
  std::string created_at;  // RFC 3339, UTC
  int location_count = 0;
};

struct NewMap {
  std::string name;
  std::string yaml_text;  // as imported
  std::string image;      // the PGM/PNG bytes as imported
  maps::MapYaml yaml;
  maps::OccupancyGrid grid;
};

struct MapSource {
  std::string yaml_text;
  std::string image;
};

struct LocationRecord {
  std::string id;
  std::string map_id;
  maps::LocationSpec spec;
};

struct ObjectRecord {
  std::string id;
  std::string name;
  std::vector<std::string> categories;  // what the category detector finds it as ("mug")
};

struct PriorRecord {
  std::string location_id;
  std::string location_name;
  std::string map_id;
  std::string object;
  PriorCategory category = PriorCategory::kImpossible;
};

// Keyset pagination: rows with a row id above `after_row`, at most `limit` of them.
struct PageRequest {
  std::int64_t after_row = 0;
  int limit = 50;
};

template <typename T>
struct Page {
  std::vector<T> items;
  std::optional<std::int64_t> next_after_row;  // set when more rows follow
};

struct ImportResult {
  std::vector<LocationRecord> locations;
  std::vector<std::string> created_objects;
};

}  // namespace seekd::storage
