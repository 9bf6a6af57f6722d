#pragma once
// Look-ups in a constant table of pairs, both ways: the stored words of an enum, or the API's
// value of one of seekd's.

#include <array>
#include <cstddef>
#include <optional>
#include <utility>

namespace seekd {

template <typename A, typename B, std::size_t N>
constexpr std::optional<B> SecondOf(const std::array<std::pair<A, B>, N>& table, const A& a) {
  for (const auto& [x, y] : table) {
    if (x == a) return y;
  }
  return std::nullopt;
}

template <typename A, typename B, std::size_t N>
constexpr std::optional<A> FirstOf(const std::array<std::pair<A, B>, N>& table, const B& b) {
  for (const auto& [x, y] : table) {
    if (y == b) return x;
  }
  return std::nullopt;
}

}  // namespace seekd
