#pragma once
// Random homes for experiments: a grid of rectangular rooms joined by doors, furniture polygons
// in the rooms, priors per (object, piece), where each object really is, and a start pose. The
// map comes out as map_server files (YAML + PGM bytes) and is decoded by the same importer that
// serves clients, so a generated home is stored and planned on exactly like an imported one.
// Deterministic for a given seed.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/maps/geojson.hpp"
#include "seekd/maps/occupancy_grid.hpp"

namespace seekd::experiments {

struct HomeOptions {
  int rooms_x = 2;  // rooms per row
  int rooms_y = 2;  // rows of rooms
  double room_min_m = 3.0;
  double room_max_m = 5.0;
  int furniture_min = 1;  // pieces per room
  int furniture_max = 3;
  int objects = 6;  // object kinds in the home (at most 10)
  int targets_min = 1;
  int targets_max = 3;
  double extra_door_probability = 0.25;  // doors beyond the spanning tree, per shared wall
  double resolution_m = 0.05;
  std::uint64_t seed = 1;
};

// A named family of homes: "small" (2 x 2 rooms, about the arena's size), "medium" (3 x 3),
// "large" (5 x 5) and "hall" (one open 20-24 m room with furniture scattered: the paper's
// "vast space"). nullopt-like: INVALID_ARGUMENT for another name.
[[nodiscard]] Result<HomeOptions> HomeLayout(const std::string& name);

struct PlacedObject {
  std::string object;
  std::string location;  // the piece it lies on
  Eigen::Vector2d xy{0, 0};
};

struct GeneratedHome {
  std::string name;
  std::string yaml_text;  // map_server YAML, image "<name>.pgm"
  std::string image;      // PGM bytes
  maps::MapYaml yaml;
  maps::OccupancyGrid grid;
  std::vector<maps::LocationSpec> locations;
  std::vector<std::string> targets;
  std::vector<PlacedObject> truth;  // every object of the home
  Eigen::Vector3d start{0, 0, 0};   // x, y (m), yaw (rad)
};

// INVALID_ARGUMENT for options out of range. Every piece of furniture has a viewpoint the robot
// (radius 0.25 m) can reach from the start; every object has a piece where it is not impossible
// and lies on one drawn with probability in proportion to its category's weight there
// (guaranteed 1.0, likely 0.6, unlikely 0.2).
[[nodiscard]] Result<GeneratedHome> GenerateHome(const HomeOptions& options,
                                                 const std::string& name);

}  // namespace seekd::experiments

namespace seekd::experiments {

// Writes <name>.yaml, <name>.pgm, <name>.geojson, <name>-scenarios.json (an experiment 2
// scenario file that seekd-lab --scenarios runs) and <name>.png (a picture: walls, furniture,
// the objects as dots, the targets ringed, the start as a triangle) into `dir`. Returns the
// files written.
[[nodiscard]] Result<std::vector<std::string>> ExportHome(const GeneratedHome& home,
                                                          const std::string& dir);

}  // namespace seekd::experiments
