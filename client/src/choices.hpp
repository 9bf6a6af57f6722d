#pragma once
// The words seekctl accepts for the API's enums, in one place.

#include <map>
#include <string>
#include <vector>

#include "seekd/v1/search.pb.h"

namespace seekd::client {

inline const std::map<std::string, seekd::v1::CostFunction>& CostFunctions() {
  static const std::map<std::string, seekd::v1::CostFunction> m = {
      {"normal", seekd::v1::NORMAL},
      {"weighted", seekd::v1::WEIGHTED},
      {"quadratic", seekd::v1::QUADRATIC},
      {"expected_time", seekd::v1::EXPECTED_TIME}};
  return m;
}
inline constexpr const char* kCostHelp =
    "normal, weighted, quadratic (the paper's) or expected_time (minimise the expected time to "
    "find)";

inline constexpr const char* kCategoriesHelp =
    "What the category detector finds it as, comma-separated, e.g. mug,shoes,person (an unknown "
    "word is refused with the list of known ones)";

// "a, b, c" from a repeated string field.
template <typename Strings>
std::string Joined(const Strings& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

inline const std::map<std::string, seekd::v1::Strategy>& Strategies() {
  static const std::map<std::string, seekd::v1::Strategy> m = {
      {"step-by-step", seekd::v1::STEP_BY_STEP},
      {"precomputed-points", seekd::v1::PRECOMPUTED_POINTS},
      {"visit-only", seekd::v1::VISIT_ONLY}};
  return m;
}

template <typename M>
std::vector<std::string> Words(const M& m) {
  std::vector<std::string> out;
  for (const auto& [k, v] : m) out.push_back(k);
  return out;
}

}  // namespace seekd::client
