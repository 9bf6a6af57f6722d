#pragma once
// Prior categories: how likely an object is on a location (the paper's section 2.4).

#include <optional>
#include <string_view>

namespace seekd {

enum class PriorCategory : int {
  kImpossible = 0,  // value 0
  kUnlikely = 1,    // value 1
  kLikely = 2,      // value 2
  kGuaranteed = 3,  // value 3
};

// The paper's category value c in {0, 1, 2, 3}.
constexpr int CategoryValue(PriorCategory c) { return static_cast<int>(c); }

constexpr std::string_view ToString(PriorCategory c) {
  switch (c) {
    case PriorCategory::kImpossible:
      return "impossible";
    case PriorCategory::kUnlikely:
      return "unlikely";
    case PriorCategory::kLikely:
      return "likely";
    case PriorCategory::kGuaranteed:
      return "guaranteed";
  }
  return "impossible";
}

// Parses the lower-case category word; nullopt for anything else.
constexpr std::optional<PriorCategory> ParsePriorCategory(std::string_view word) {
  if (word == "impossible") return PriorCategory::kImpossible;
  if (word == "unlikely") return PriorCategory::kUnlikely;
  if (word == "likely") return PriorCategory::kLikely;
  if (word == "guaranteed") return PriorCategory::kGuaranteed;
  return std::nullopt;
}

}  // namespace seekd
