#include "seekd/storage/records.hpp"

#include <charconv>

namespace seekd::storage {

std::string FormatId(std::string_view kind, std::int64_t row) {
  return std::string(kind) + "-" + std::to_string(row);
}

std::optional<std::int64_t> ParseId(std::string_view kind, std::string_view id) {
  if (id.size() <= kind.size() + 1 || id.substr(0, kind.size()) != kind || id[kind.size()] != '-') {
    return std::nullopt;
  }
  const std::string_view digits = id.substr(kind.size() + 1);
  std::int64_t row = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), row);
  if (ec != std::errc() || end != digits.data() + digits.size() || row <= 0) return std::nullopt;
  return row;
}

}  // namespace seekd::storage
