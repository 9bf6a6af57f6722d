#include "seekd/maps/occupancy_grid.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <utility>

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

// Width and height from a PNG's IHDR chunk or a binary/ASCII PGM header; nullopt otherwise.
std::optional<std::pair<std::uint64_t, std::uint64_t>> PeekImageSize(std::string_view bytes) {
  static constexpr std::string_view kPngSignature("\x89PNG\r\n\x1a\n", 8);
  if (bytes.size() >= 24 && bytes.substr(0, 8) == kPngSignature) {
    auto be32 = [&](size_t at) {
      std::uint64_t v = 0;
      for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<std::uint8_t>(bytes[at + i]);
      return v;
    };
    return std::pair{be32(16), be32(20)};
  }
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2')) {
    std::uint64_t numbers[2];
    int found = 0;
    size_t i = 2;
    while (i < bytes.size() && found < 2) {
      const char ch = bytes[i];
      if (ch == '#') {
        while (i < bytes.size() && bytes[i] != '\n') ++i;
      } else if (std::isdigit(static_cast<unsigned char>(ch))) {
        std::uint64_t v = 0;
        while (i < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[i])) &&
               v < (1ull << 40)) {
          v = v * 10 + static_cast<std::uint64_t>(bytes[i] - '0');
          ++i;
        }
        numbers[found++] = v;
      } else {
        ++i;
      }
    }
    if (found == 2) return std::pair{numbers[0], numbers[1]};
  }
  return std::nullopt;
}

}  // namespace

Result<MapYaml> ParseMapYaml(std::string_view yaml_text) {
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
  MapYaml yaml;
  auto resolution = ReadNumber(root, "resolution");
  if (!resolution.ok()) return resolution.status();
  if (!std::isfinite(*resolution) || *resolution <= 0) {
    return Status::InvalidArgument(
        "map YAML: resolution must be a positive finite number of "
        "metres per cell, got " +
        root["resolution"].as<std::string>());
  }
  yaml.resolution = *resolution;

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

  auto occupied = ReadNumber(root, "occupied_thresh");
  if (!occupied.ok()) return occupied.status();
  auto free = ReadNumber(root, "free_thresh");
  if (!free.ok()) return free.status();
  for (auto [name, v] :
       {std::pair{"occupied_thresh", *occupied}, std::pair{"free_thresh", *free}}) {
    if (!std::isfinite(v) || v < 0 || v > 1) {
      return Status::InvalidArgument(std::string("map YAML: ") + name +
                                     " must lie in [0, 1], got " + std::to_string(v));
    }
  }
  if (*free >= *occupied) {
    return Status::InvalidArgument("map YAML: free_thresh (" + std::to_string(*free) +
                                   ") must be below occupied_thresh (" + std::to_string(*occupied) +
                                   ")");
  }
  yaml.occupied_thresh = *occupied;
  yaml.free_thresh = *free;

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
      return Status::InvalidArgument("map YAML: unsupported mode '" + m +
                                     "' (use trinary, scale or raw)");
    }
  }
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
  // Refuse an oversized image from its header, before its pixels are decoded.
  if (auto size = PeekImageSize(image_bytes)) {
    SEEKD_RETURN_IF_ERROR(CheckSize(size->first, size->second, limits));
  }
  const cv::Mat raw(1, static_cast<int>(image_bytes.size()), CV_8UC1,
                    const_cast<char*>(image_bytes.data()));
  cv::Mat image;
  try {
    image = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) {
    return Status::InvalidArgument("map image does not decode (expected a PGM or PNG file)");
  }
  SEEKD_RETURN_IF_ERROR(CheckSize(image.cols, image.rows, limits));
  if (image.depth() != CV_8U) {
    return Status::InvalidArgument("map image must have 8 bits per channel");
  }
  cv::Mat grey;
  if (image.channels() == 1) {
    grey = image;
  } else if (image.channels() == 3 || image.channels() == 4) {
    // map_server averages the colour channels (alpha is not part of the average).
    cv::Mat channels[4];
    cv::split(image, channels);
    cv::Mat sum;
    cv::add(channels[0], 0, sum, cv::noArray(), CV_32S);
    cv::add(sum, channels[1], sum, cv::noArray(), CV_32S);
    cv::add(sum, channels[2], sum, cv::noArray(), CV_32S);
    sum.convertTo(grey, CV_8U, 1.0 / 3.0);
  } else {
    cv::Mat channels[2];
    cv::split(image, channels);
    grey = channels[0];
  }

  GridInfo info;
  info.resolution = yaml.resolution;
  info.origin_x = yaml.origin.x();
  info.origin_y = yaml.origin.y();
  info.origin_yaw = yaml.origin.z();
  info.width = grey.cols;
  info.height = grey.rows;

  std::vector<std::int8_t> cells(static_cast<size_t>(grey.cols) * grey.rows);
  for (int r = 0; r < grey.rows; ++r) {
    const std::uint8_t* px = grey.ptr<std::uint8_t>(r);
    const int row = grey.rows - 1 - r;  // the image's top row is the map's far edge
    for (int c = 0; c < grey.cols; ++c) {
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
      cells[static_cast<size_t>(row) * grey.cols + c] = cell;
    }
  }
  return OccupancyGrid(info, std::move(cells));
}

}  // namespace seekd::maps
