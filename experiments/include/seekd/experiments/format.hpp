#pragma once
// Number formatting for the experiments' reports and CSVs.

#include <cstdio>
#include <string>

namespace seekd::experiments {

// Fixed-point text with `digits` decimals.
inline std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace seekd::experiments
