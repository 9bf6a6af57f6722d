#pragma once
// Candidate viewpoints around a location (the paper's section 2.5): points whose distance to
// the polygon lies in [thresh_min, thresh_max], where the robot fits and that it can reach.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "seekd/maps/costmap.hpp"
#include "seekd/maps/polygon.hpp"

namespace seekd::maps {

struct ViewpointOptions {
  // Band of distances from the polygon's boundary, m. The paper gives no values; these keep the
  // robot (radius 0.25 m) clear of the furniture yet close enough to see its surface.
  double thresh_min_m = 0.35;
  double thresh_max_m = 0.9;
  int candidates = 24;      // points kept per location (at most)
  int max_attempts = 3000;  // random samples tried per location
};

// Uniform double in [lo, hi) from the generator's raw bits, identical on every platform.
double UniformReal(std::mt19937_64& rng, double lo, double hi);

// Samples points uniformly in the polygon's bounding box grown by thresh_max and keeps those
// outside the polygon, with their boundary distance (minimum over all edges) in the band, in a
// free costmap cell whose component label is `start_component` (reachable from the start; pass
// -1 to skip that check). Deterministic for a given generator state.
std::vector<Eigen::Vector2d> GenerateViewpoints(const Polygon& polygon, const Costmap& costmap,
                                                std::int32_t start_component,
                                                const ViewpointOptions& options,
                                                std::mt19937_64& rng);

}  // namespace seekd::maps
