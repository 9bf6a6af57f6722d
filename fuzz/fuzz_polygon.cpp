// Polygon validation, differentially: the O(n log n) sweep must agree with the O(n^2)
// definition on every polygon. Input: pairs of int8 coordinates (a small grid, so collinear,
// touching and repeated points are common), scaled by a power of ten from the first byte.
#include <cmath>
#include <cstdint>

#include "seekd/maps/polygon.hpp"

namespace {

using seekd::maps::Polygon;
using seekd::maps::SegmentsIntersect;

bool Overlap(const Eigen::Vector2d& shared, const Eigen::Vector2d& u, const Eigen::Vector2d& w) {
  const Eigen::Vector2d a = u - shared, b = w - shared;
  return a.x() * b.y() - a.y() * b.x() == 0 && a.dot(b) > 0;
}

bool BruteForce(const Polygon& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const auto &a = p[i], &b = p[(i + 1) % n], &c = p[j], &d = p[(j + 1) % n];
      if (j == i + 1) {
        if (Overlap(b, a, d)) return true;
      } else if (i == 0 && j == n - 1) {
        if (Overlap(a, b, c)) return true;
      } else if (SegmentsIntersect(a, b, c, d)) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 7 || size > 1 + 2 * 64) return -1;
  const double scale = std::pow(10.0, static_cast<int>(data[0] % 8) - 4);  // 1e-4 .. 1e3 m
  Polygon polygon;
  for (std::size_t i = 1; i + 1 < size; i += 2) {
    polygon.emplace_back(static_cast<std::int8_t>(data[i]) * scale,
                         static_cast<std::int8_t>(data[i + 1]) * scale);
  }
  polygon = seekd::maps::Normalised(std::move(polygon));
  (void)seekd::maps::ValidatePolygon(polygon);
  if (polygon.size() < 3) return 0;
  // At scale 1 the coordinates are small integers and the brute force is exact in double;
  // elsewhere only the validation runs.
  if (data[0] % 8 == 4 &&
      seekd::maps::FindSelfContact(polygon).has_value() != BruteForce(polygon)) {
    __builtin_trap();
  }
  return 0;
}
