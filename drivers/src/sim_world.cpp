#include "seekd/driver/sim_world.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "seekd/maps/geojson.hpp"
#include "seekd/maps/occupancy_grid.hpp"

namespace seekd::driver {
namespace {

Result<std::string> Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InvalidArgument("cannot read " + path.string());
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// map_server names its image relative to the YAML file.
Result<std::filesystem::path> ImageOf(const std::filesystem::path& map_yaml,
                                      const std::string& yaml_text) {
  try {
    const YAML::Node node = YAML::Load(yaml_text);
    if (!node["image"]) return Status::InvalidArgument(map_yaml.string() + " names no image");
    std::filesystem::path image = node["image"].as<std::string>();
    return image.is_absolute() ? image : map_yaml.parent_path() / image;
  } catch (const YAML::Exception& e) {
    return Status::InvalidArgument(map_yaml.string() + ": " + e.what());
  }
}

}  // namespace

Result<hw::SimWorld> LoadSimWorld(const std::filesystem::path& map_yaml,
                                  const std::filesystem::path& furniture_geojson,
                                  std::vector<hw::SimObject> objects, std::vector<double>* heights) {
  SEEKD_ASSIGN_OR_RETURN(auto yaml_text, Slurp(map_yaml));
  auto yaml = maps::ParseMapYaml(yaml_text);
  if (!yaml.ok()) return yaml.status().WithPrefix(map_yaml.string());
  SEEKD_ASSIGN_OR_RETURN(auto image_path, ImageOf(map_yaml, yaml_text));
  SEEKD_ASSIGN_OR_RETURN(auto image, Slurp(image_path));
  auto grid = maps::DecodeMapImage(*yaml, image);
  if (!grid.ok()) return grid.status().WithPrefix(image_path.string());
  hw::SimWorld world;
  if (!furniture_geojson.empty()) {
    SEEKD_ASSIGN_OR_RETURN(auto text, Slurp(furniture_geojson));
    auto specs = maps::ParseLocationsGeoJson(text, &grid->info());
    if (!specs.ok()) return specs.status().WithPrefix(furniture_geojson.string());
    for (const auto& s : *specs) {
      world.furniture.push_back(s.polygon);
      world.levels.push_back(s.levels.empty() ? maps::LevelStack{} : maps::LevelsOf(s));
      if (heights) heights->push_back(s.height_m);
    }
  }
  world.grid = std::make_shared<const maps::OccupancyGrid>(std::move(grid).value());
  world.objects = std::move(objects);
  return world;
}

}  // namespace seekd::driver
