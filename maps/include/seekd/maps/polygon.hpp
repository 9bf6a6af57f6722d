#pragma once
// Polygons in the map frame (metres): validation, area, centroid, containment, distance.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <random>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/maps/occupancy_grid.hpp"

namespace seekd::maps {

// Vertices in order, not closed: the first vertex is not repeated at the end.
using Polygon = std::vector<Eigen::Vector2d>;

// Removes a closing vertex equal to the first and consecutive duplicate vertices.
Polygon Normalised(Polygon polygon);

// Input limits (docs/reliability.md): a polygon has at most this many vertices, each within
// this distance of the map frame's origin on both axes.
inline constexpr std::size_t kMaxPolygonVertices = 10'000;
inline constexpr double kMaxPolygonCoordinate = 1e5;  // m

// Checks a normalised polygon: 3 to kMaxPolygonVertices distinct vertices, finite coordinates
// within kMaxPolygonCoordinate, non-zero area, no two edges crossing or touching except
// neighbours at their shared vertex, and (when `grid` is given) every vertex on the map.
// INVALID_ARGUMENT with the reason otherwise. O(n log n) and exact (FindSelfContact).
[[nodiscard]] Status ValidatePolygon(const Polygon& polygon, const GridInfo* grid = nullptr);

// Two edges of a polygon that meet where they should not (edge i runs from vertex i to i + 1).
// `repeated_vertex`: `first` and `second` are then vertices, the same point visited twice.
struct EdgeContact {
  std::size_t first = 0, second = 0;
  bool repeated_vertex = false;
};

// The first contact found between non-neighbouring edges, a vertex visited twice, or
// neighbouring edges folding back onto each other; nullopt for a simple polygon. A sweep,
// O(n log n), exact on coordinates snapped to 1 nm (|coordinates| <= kMaxPolygonCoordinate).
std::optional<EdgeContact> FindSelfContact(const Polygon& polygon);

// True when every vertex lies on the line through the first two (exact, as FindSelfContact).
bool AllCollinear(const Polygon& polygon);

// Signed area by the shoelace formula, m^2: positive for counter-clockwise vertices.
double SignedArea(const Polygon& polygon);

// Exact area centroid (shoelace), m. The polygon must have non-zero area.
Eigen::Vector2d Centroid(const Polygon& polygon);

// The paper's centroid: the mean of `samples` uniform points in the bounding box that pass the
// even-odd test. Deterministic for a given generator state. Returns the vertex mean if no sample
// lands inside.
Eigen::Vector2d MonteCarloCentroid(const Polygon& polygon, int samples, std::mt19937_64& rng);

// Even-odd (horizontal ray) test. Points exactly on an edge may fall either way.
bool ContainsEvenOdd(const Polygon& polygon, const Eigen::Vector2d& p);

// Distance from p to the segment [v, w] by projection clamped to the segment (eqs. 2.3-2.4), m.
double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& v,
                            const Eigen::Vector2d& w);

// Distance from p to the polygon's boundary: the minimum over all edges, m. (The paper's
// algorithm 2.1 returns after the first edge; this does not.)
double PointPolygonDistance(const Polygon& polygon, const Eigen::Vector2d& p);

// The point of the polygon's boundary nearest to p (its first vertex for a polygon of one).
Eigen::Vector2d NearestOnBoundary(const Polygon& polygon, const Eigen::Vector2d& p);

// True when the closed segments [a, b] and [c, d] share at least one point (exact, as
// FindSelfContact).
bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d);

}  // namespace seekd::maps
