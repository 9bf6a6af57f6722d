#include "seekd/maps/viewpoints.hpp"

namespace seekd::maps {

double UniformReal(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
  return lo + (hi - lo) * u;
}

std::vector<Eigen::Vector2d> GenerateViewpoints(const Polygon& polygon, const Costmap& costmap,
                                                std::int32_t start_component,
                                                const ViewpointOptions& options,
                                                std::mt19937_64& rng) {
  Eigen::Vector2d lo = polygon.front(), hi = polygon.front();
  for (const auto& v : polygon) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  lo.array() -= options.thresh_max_m;
  hi.array() += options.thresh_max_m;
  const auto& components = costmap.Components();
  std::vector<Eigen::Vector2d> kept;
  for (int attempt = 0;
       attempt < options.max_attempts && static_cast<int>(kept.size()) < options.candidates;
       ++attempt) {
    const Eigen::Vector2d p(UniformReal(rng, lo.x(), hi.x()), UniformReal(rng, lo.y(), hi.y()));
    if (ContainsEvenOdd(polygon, p)) continue;
    const double d = PointPolygonDistance(polygon, p);
    if (d < options.thresh_min_m || d > options.thresh_max_m) continue;
    const auto cell = costmap.CellAt(p);
    if (!cell || !costmap.IsFree(*cell)) continue;
    if (start_component >= 0 && components[costmap.Index(*cell)] != start_component) continue;
    kept.push_back(p);
  }
  return kept;
}

}  // namespace seekd::maps
