#include "seekd/maps/occupancy_grid.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "seekd/maps/image_codec.hpp"

namespace seekd::maps {

std::string_view ToString(MapMode mode) {
  switch (mode) {
    case MapMode::kTrinary:
      return "trinary";
    case MapMode::kScale:
      return "scale";
    case MapMode::kRaw:
      return "raw";
  }
  return "trinary";
}

Eigen::Vector2d GridInfo::WorldToGrid(const Eigen::Vector2d& p_map) const {
  const double c = std::cos(origin_yaw), s = std::sin(origin_yaw);
  const Eigen::Vector2d d = p_map - Eigen::Vector2d(origin_x, origin_y);
  // Rotate into the grid frame (inverse of the origin's yaw).
  return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y()) / resolution;
}

Eigen::Vector2d GridInfo::CellCentre(int col, int row) const {
  const double gx = (col + 0.5) * resolution, gy = (row + 0.5) * resolution;
  const double c = std::cos(origin_yaw), s = std::sin(origin_yaw);
  return {origin_x + c * gx - s * gy, origin_y + s * gx + c * gy};
}

bool GridInfo::Contains(const Eigen::Vector2d& p_map) const {
  const Eigen::Vector2d g = WorldToGrid(p_map);
  return g.x() >= 0 && g.y() >= 0 && g.x() <= width && g.y() <= height;
}

OccupancyGrid::OccupancyGrid(GridInfo info, std::vector<std::int8_t> cells)
    : info_(info), cells_(std::move(cells)) {}

CellCounts OccupancyGrid::Counts() const {
  CellCounts counts;
  for (std::int8_t v : cells_) {
    if (v == kFree)
      ++counts.free;
    else if (v == kUnknown)
      ++counts.unknown;
    else
      ++counts.occupied;
  }
  return counts;
}

namespace {

Result<double> ReadNumber(const YAML::Node& root, const char* key) {
  const YAML::Node node = root[key];
  if (!node) return Status::InvalidArgument(std::string("map YAML: missing field '") + key + "'");
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    return Status::InvalidArgument(std::string("map YAML: field '") + key + "' is not a number");
  }
}

Status CheckSize(std::uint64_t width, std::uint64_t height, const ImportLimits& limits) {
  if (width > static_cast<std::uint64_t>(limits.max_width) ||
      height > static_cast<std::uint64_t>(limits.max_height) || width * height > limits.max_cells) {
    return Status::ResourceExhausted(
        "map image is " + std::to_string(width) + " x " + std::to_string(height) +
        " cells; the limit is " + std::to_string(limits.max_width) + " x " +
        std::to_string(limits.max_height) + " and " + std::to_string(limits.max_cells) + " cells");
  }
  return Status::Ok();
}

// One grey sample per pixel: map_server averages the colour channels (alpha is not part of the
// average) and takes the grey of grey + alpha.
std::vector<std::uint8_t> ToGrey(const Image8& image) {
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  std::vector<std::uint8_t> grey(n);
  const std::uint8_t* px = image.pixels.data();
  for (std::size_t i = 0; i < n; ++i, px += image.channels) {
    grey[i] = image.channels >= 3 ? static_cast<std::uint8_t>((px[0] + px[1] + px[2]) / 3) : px[0];
  }
  return grey;
}

// A key given twice is an error: yaml-cpp would keep the first silently.
Status CheckUniqueKeys(const YAML::Node& root) {
  std::set<std::string> keys;
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>("");
    if (!keys.insert(key).second) {
      return Status::InvalidArgument("map YAML: the key " + Quoted(key) + " appears twice");
    }
  }
  return Status::Ok();
}

// Values a real map has; anything else is a mistake that would make every geometry meaningless.
Status CheckBounds(const MapYaml& yaml) {
  if (yaml.resolution < kMinResolution || yaml.resolution > kMaxResolution) {
    return Status::InvalidArgument("map YAML: resolution must lie in [" +
                                   std::to_string(kMinResolution) + ", " +
                                   std::to_string(kMaxResolution) + "] m per cell");
  }
  if (std::abs(yaml.origin.x()) > kMaxOriginOffset ||
      std::abs(yaml.origin.y()) > kMaxOriginOffset || std::abs(yaml.origin.z()) > kMaxOriginYaw) {
    return Status::InvalidArgument(
        "map YAML: origin x and y must lie within 100 km of 0 and yaw "
        "within 100 rad");
  }
  return Status::Ok();
}

}  // namespace

namespace {

// The YAML document, refused when too long, not a mapping or with a key given twice.
Result<YAML::Node> LoadMapYaml(std::string_view yaml_text) {
  if (yaml_text.size() > kMaxYamlBytes) {
    return Status::InvalidArgument("map YAML is " + std::to_string(yaml_text.size()) +
                                   " bytes; a map_server YAML is a few lines (limit " +
                                   std::to_string(kMaxYamlBytes) + " bytes)");
  }
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    return Status::InvalidArgument(std::string("map YAML does not parse: ") + e.what());
  }
  if (!root.IsMap()) {
    return Status::InvalidArgument(
        "map YAML must be a mapping with resolution, origin, "
        "occupied_thresh and free_thresh");
  }
  SEEKD_RETURN_IF_ERROR(CheckUniqueKeys(root));
  return root;
}

Status ReadResolution(const YAML::Node& root, MapYaml& yaml) {
  SEEKD_ASSIGN_OR_RETURN(auto resolution, ReadNumber(root, "resolution"));
  if (!std::isfinite(resolution) || resolution <= 0) {
    return Status::InvalidArgument(
        "map YAML: resolution must be a positive finite number of "
        "metres per cell, got " +
        root["resolution"].as<std::string>());
  }
  yaml.resolution = resolution;
  return Status::Ok();
}

Status ReadOrigin(const YAML::Node& root, MapYaml& yaml) {
  const YAML::Node origin = root["origin"];
  if (!origin) return Status::InvalidArgument("map YAML: missing field 'origin'");
  if (!origin.IsSequence() || origin.size() != 3) {
    return Status::InvalidArgument("map YAML: origin must be a list [x, y, yaw]");
  }
  for (int i = 0; i < 3; ++i) {
    try {
      yaml.origin[i] = origin[i].as<double>();
    } catch (const YAML::Exception&) {
      return Status::InvalidArgument("map YAML: origin must hold three numbers [x, y, yaw]");
    }
    if (!std::isfinite(yaml.origin[i])) {
      return Status::InvalidArgument("map YAML: origin values must be finite");
    }
  }
  return Status::Ok();
}

Status ReadThresholds(const YAML::Node& root, MapYaml& yaml) {
  SEEKD_ASSIGN_OR_RETURN(auto occupied, ReadNumber(root, "occupied_thresh"));
  SEEKD_ASSIGN_OR_RETURN(auto free, ReadNumber(root, "free_thresh"));
  for (auto [name, v] : {std::pair{"occupied_thresh", occupied}, std::pair{"free_thresh", free}}) {
    if (!std::isfinite(v) || v < 0 || v > 1) {
      return Status::InvalidArgument(std::string("map YAML: ") + name +
                                     " must lie in [0, 1], got " + std::to_string(v));
    }
  }
  if (free >= occupied) {
    return Status::InvalidArgument("map YAML: free_thresh (" + std::to_string(free) +
                                   ") must be below occupied_thresh (" + std::to_string(occupied) +
                                   ")");
  }
  yaml.occupied_thresh = occupied;
  yaml.free_thresh = free;
  return Status::Ok();
}

// The optional negate and mode.
Status ReadInterpretation(const YAML::Node& root, MapYaml& yaml) {
  if (const YAML::Node negate = root["negate"]) {
    try {
      yaml.negate = negate.as<int>() != 0;
    } catch (const YAML::Exception&) {
      try {
        yaml.negate = negate.as<bool>();
      } catch (const YAML::Exception&) {
        return Status::InvalidArgument("map YAML: negate must be 0 or 1");
      }
    }
  }
  if (const YAML::Node mode = root["mode"]) {
    const std::string m = mode.as<std::string>("");
    if (m == "trinary")
      yaml.mode = MapMode::kTrinary;
    else if (m == "scale")
      yaml.mode = MapMode::kScale;
    else if (m == "raw")
      yaml.mode = MapMode::kRaw;
    else {
      return Status::InvalidArgument("map YAML: unsupported mode " + Quoted(m) +
                                     " (use trinary, scale or raw)");
    }
  }
  return Status::Ok();
}

}  // namespace

Result<MapYaml> ParseMapYaml(std::string_view yaml_text) {
  SEEKD_ASSIGN_OR_RETURN(const YAML::Node root, LoadMapYaml(yaml_text));
  MapYaml yaml;
  SEEKD_RETURN_IF_ERROR(ReadResolution(root, yaml));
  SEEKD_RETURN_IF_ERROR(ReadOrigin(root, yaml));
  SEEKD_RETURN_IF_ERROR(ReadThresholds(root, yaml));
  SEEKD_RETURN_IF_ERROR(ReadInterpretation(root, yaml));
  SEEKD_RETURN_IF_ERROR(CheckBounds(yaml));
  return yaml;
}

Result<OccupancyGrid> DecodeMapImage(const MapYaml& yaml, std::string_view image_bytes,
                                     const ImportLimits& limits) {
  if (image_bytes.empty()) return Status::InvalidArgument("map image is empty");
  if (image_bytes.size() > limits.max_image_bytes) {
    return Status::ResourceExhausted("map image is " + std::to_string(image_bytes.size()) +
                                     " bytes; the limit is " +
                                     std::to_string(limits.max_image_bytes));
  }
  // Refuse anything but PGM and PNG, and an oversized image, from the header alone.
  SEEKD_ASSIGN_OR_RETURN(auto header, ReadImageHeader(image_bytes));
  SEEKD_RETURN_IF_ERROR(CheckSize(header.width, header.height, limits));
  SEEKD_ASSIGN_OR_RETURN(auto decoded, DecodeImage(image_bytes));
  const std::vector<std::uint8_t> grey = ToGrey(decoded);
  const int cols = decoded.width, rows = decoded.height;

  GridInfo info;
  info.resolution = yaml.resolution;
  info.origin_x = yaml.origin.x();
  info.origin_y = yaml.origin.y();
  info.origin_yaw = yaml.origin.z();
  info.width = cols;
  info.height = rows;

  std::vector<std::int8_t> cells(static_cast<size_t>(cols) * rows);
  for (int r = 0; r < rows; ++r) {
    const std::uint8_t* px = grey.data() + static_cast<size_t>(r) * cols;
    const int row = rows - 1 - r;  // the image's top row is the map's far edge
    for (int c = 0; c < cols; ++c) {
      const int value = px[c];
      std::int8_t cell;
      if (yaml.mode == MapMode::kRaw) {
        cell = value <= 100 ? static_cast<std::int8_t>(value) : kUnknown;
      } else {
        const double occ = yaml.negate ? value / 255.0 : (255 - value) / 255.0;
        if (occ > yaml.occupied_thresh) {
          cell = kOccupied;
        } else if (occ < yaml.free_thresh) {
          cell = kFree;
        } else if (yaml.mode == MapMode::kTrinary) {
          cell = kUnknown;
        } else {
          const double ratio = (occ - yaml.free_thresh) / (yaml.occupied_thresh - yaml.free_thresh);
          cell = static_cast<std::int8_t>(1 + std::lround(98 * ratio));
        }
      }
      cells[static_cast<size_t>(row) * cols + c] = cell;
    }
  }
  return OccupancyGrid(info, std::move(cells));
}

}  // namespace seekd::maps
