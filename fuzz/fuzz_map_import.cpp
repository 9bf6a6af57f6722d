// Map import: map_server YAML, then the PGM/PNG image it goes with. Input: a 4-byte
// little-endian length of the YAML, the YAML, the image bytes.
#include <cstdint>
#include <cstring>
#include <string_view>

#include "seekd/maps/image_codec.hpp"
#include "seekd/maps/occupancy_grid.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return -1;
  std::uint32_t yaml_size = 0;
  std::memcpy(&yaml_size, data, 4);
  const std::string_view rest(reinterpret_cast<const char*>(data) + 4, size - 4);
  if (yaml_size > rest.size()) return -1;
  const std::string_view yaml = rest.substr(0, yaml_size);
  const std::string_view image = rest.substr(yaml_size);
  // The decoders on their own, then the import as seekd does it.
  (void)seekd::maps::ReadImageHeader(image);
  seekd::maps::ImportLimits limits;
  limits.max_width = limits.max_height = 2048;  // keep each run quick
  limits.max_cells = 1 << 20;
  auto parsed = seekd::maps::ParseMapYaml(yaml);
  if (!parsed.ok()) return 0;
  auto grid = seekd::maps::DecodeMapImage(*parsed, image, limits);
  if (grid.ok() && static_cast<std::uint64_t>(grid->info().width) * grid->info().height >
                       limits.max_cells) {
    __builtin_trap();
  }
  return 0;
}
