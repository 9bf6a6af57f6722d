// seekd.yaml: any text gives a configuration or a clear error, never an escaped exception.
#include <cstdint>
#include <string_view>

#include "seekd/server/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return -1;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto config = seekd::server::ParseConfig(text, "config");
  if (!config.ok() && config.status().message().empty()) __builtin_trap();
  return 0;
}
