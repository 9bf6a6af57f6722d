#pragma once
// The world a simulator driver runs on, read from the files a user has: a ROS map_server YAML
// (with its PGM/PNG image beside it) and the furniture as GeoJSON (seekd's location format).

#include <filesystem>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/hw/sim/robot.hpp"

namespace seekd::driver {

// INVALID_ARGUMENT naming the file for one that cannot be read or parsed. `heights`, when
// given, receives each piece of furniture's height_m (in the order of world.furniture).
[[nodiscard]] Result<hw::SimWorld> LoadSimWorld(const std::filesystem::path& map_yaml,
                                                const std::filesystem::path& furniture_geojson,
                                                std::vector<hw::SimObject> objects,
                                                std::vector<double>* heights = nullptr);

}  // namespace seekd::driver
