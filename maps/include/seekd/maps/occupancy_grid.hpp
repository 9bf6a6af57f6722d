#pragma once
// Occupancy grids imported from ROS map_server files (YAML + PGM/PNG image).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/status.hpp"

namespace seekd::maps {

// Cell values, as in nav_msgs/OccupancyGrid.
inline constexpr std::int8_t kFree = 0;
inline constexpr std::int8_t kOccupied = 100;
inline constexpr std::int8_t kUnknown = -1;

// How pixel values become occupancy, as in ROS map_server.
enum class MapMode { kTrinary, kScale, kRaw };
std::string_view ToString(MapMode mode);

// The map_server YAML fields seekd uses.
struct MapYaml {
  double resolution = 0.0;          // m per cell
  Eigen::Vector3d origin{0, 0, 0};  // x (m), y (m), yaw (rad) of the lower-left cell corner
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

// Geometry of a grid in the map frame. Cell (col, row) has row 0 at the bottom (y up), as the
// map frame, so the image's top row is the grid's last row.
struct GridInfo {
  double resolution = 0.05;  // m per cell
  double origin_x = 0.0;     // m
  double origin_y = 0.0;     // m
  double origin_yaw = 0.0;   // rad
  int width = 0;             // cells
  int height = 0;            // cells

  // Map-frame point (m) -> continuous cell coordinates (col, row), not rounded.
  Eigen::Vector2d WorldToGrid(const Eigen::Vector2d& p_map) const;
  // Centre of cell (col, row) in the map frame, m.
  Eigen::Vector2d CellCentre(int col, int row) const;
  // True when the map-frame point lies on the grid.
  bool Contains(const Eigen::Vector2d& p_map) const;
};

struct CellCounts {
  std::uint64_t free = 0;
  std::uint64_t occupied = 0;
  std::uint64_t unknown = 0;
};

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  OccupancyGrid(GridInfo info, std::vector<std::int8_t> cells);

  const GridInfo& info() const { return info_; }
  int width() const { return info_.width; }
  int height() const { return info_.height; }
  // Value of cell (col, row); the caller keeps indices on the grid.
  std::int8_t at(int col, int row) const {
    return cells_[static_cast<size_t>(row) * width() + col];
  }
  const std::vector<std::int8_t>& cells() const { return cells_; }
  CellCounts Counts() const;

 private:
  GridInfo info_;
  std::vector<std::int8_t> cells_;  // row-major, row 0 at the bottom
};

// Limits on what an import may ask of the server.
struct ImportLimits {
  int max_width = 8192;                     // cells
  int max_height = 8192;                    // cells
  std::uint64_t max_cells = 25'000'000;     // e.g. 5000 x 5000
  std::size_t max_image_bytes = 64u << 20;  // 64 MiB
};

// Bounds on a map YAML (documented in docs/api.md).
inline constexpr std::size_t kMaxYamlBytes = 16 * 1024;
inline constexpr double kMinResolution = 0.001;      // m per cell
inline constexpr double kMaxResolution = 10.0;       // m per cell
inline constexpr double kMaxOriginOffset = 100'000;  // m
inline constexpr double kMaxOriginYaw = 100;         // rad

// Parses and checks map_server YAML text. INVALID_ARGUMENT for a missing or malformed field, a
// resolution that is not a positive finite number, thresholds outside [0, 1] or free >= occupied,
// or a mode other than trinary, scale or raw; for text over kMaxYamlBytes, a key given twice, a
// resolution outside [kMinResolution, kMaxResolution] or an origin beyond the bounds above.
[[nodiscard]] Result<MapYaml> ParseMapYaml(std::string_view yaml_text);

// Decodes a PGM or PNG image (8-bit grey, or colour averaged to grey as map_server does) into a
// grid (image_codec.hpp). INVALID_ARGUMENT for any other format, checked by its magic bytes, and
// for bytes that do not decode; RESOURCE_EXHAUSTED over the limits, checked from the header
// before any pixel is decoded.
[[nodiscard]] Result<OccupancyGrid> DecodeMapImage(const MapYaml& yaml,
                                                   std::string_view image_bytes,
                                                   const ImportLimits& limits = {});

}  // namespace seekd::maps
