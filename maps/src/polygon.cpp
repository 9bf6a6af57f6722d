#include "seekd/maps/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace seekd::maps {
namespace {

constexpr double kMinArea = 1e-6;  // m^2: below this a polygon counts as having no area

std::string Fmt(const Eigen::Vector2d& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f)", p.x(), p.y());
  return buf;
}

}  // namespace

Polygon Normalised(Polygon polygon) {
  Polygon out;
  out.reserve(polygon.size());
  for (const auto& v : polygon) {
    if (out.empty() || out.back() != v) out.push_back(v);
  }
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

namespace {

Status CheckVertices(const Polygon& polygon, const GridInfo* grid) {
  if (polygon.size() > kMaxPolygonVertices) {
    return Status::InvalidArgument("polygon has " + std::to_string(polygon.size()) +
                                   " vertices; at most " + std::to_string(kMaxPolygonVertices) +
                                   " are accepted");
  }
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& v = polygon[i];
    if (!std::isfinite(v.x()) || !std::isfinite(v.y())) {
      return Status::InvalidArgument("polygon vertex " + std::to_string(i) +
                                     " has a non-finite coordinate");
    }
    if (std::abs(v.x()) > kMaxPolygonCoordinate || std::abs(v.y()) > kMaxPolygonCoordinate) {
      return Status::InvalidArgument("polygon vertex " + std::to_string(i) +
                                     " is more than 100 km from the map's origin");
    }
    if (grid != nullptr && !grid->Contains(v)) {
      return Status::InvalidArgument("polygon vertex " + std::to_string(i) + " " + Fmt(v) +
                                     " lies outside the map");
    }
  }
  if (polygon.size() < 3) {
    return Status::InvalidArgument("polygon needs at least 3 distinct vertices, got " +
                                   std::to_string(polygon.size()));
  }
  return Status::Ok();
}

std::string Describe(const Polygon& polygon, const EdgeContact& c) {
  const size_t n = polygon.size();
  if (c.repeated_vertex) {
    return "polygon is self-intersecting: vertices " + std::to_string(c.first) + " and " +
           std::to_string(c.second) + " are the same point " + Fmt(polygon[c.first]);
  }
  if ((c.first + 1) % n == c.second || (c.second + 1) % n == c.first) {
    return "polygon is self-intersecting: edges " + std::to_string(c.first) + " and " +
           std::to_string(c.second) + " overlap";
  }
  const auto edge = [&](size_t i) {
    return "edge " + std::to_string(i) + " " + Fmt(polygon[i]) + "-" + Fmt(polygon[(i + 1) % n]);
  };
  return "polygon is self-intersecting: " + edge(c.first) + " meets " + edge(c.second);
}

}  // namespace

Status ValidatePolygon(const Polygon& polygon, const GridInfo* grid) {
  if (Status s = CheckVertices(polygon, grid); !s.ok()) return s;
  if (AllCollinear(polygon)) {
    return Status::InvalidArgument("polygon has zero area (its vertices are collinear)");
  }
  if (const auto contact = FindSelfContact(polygon)) {
    return Status::InvalidArgument(Describe(polygon, *contact));
  }
  if (std::abs(SignedArea(polygon)) < kMinArea) {
    return Status::InvalidArgument("polygon has zero area (below 1e-6 m^2)");
  }
  return Status::Ok();
}

double SignedArea(const Polygon& polygon) {
  double twice = 0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& p = polygon[i];
    const auto& q = polygon[(i + 1) % n];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return twice / 2;
}

Eigen::Vector2d Centroid(const Polygon& polygon) {
  // Shift to the first vertex to keep the products small (better conditioning far from 0).
  const Eigen::Vector2d o = polygon.front();
  double twice_area = 0, cx = 0, cy = 0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p = polygon[i] - o;
    const Eigen::Vector2d q = polygon[(i + 1) % n] - o;
    const double cross = p.x() * q.y() - q.x() * p.y();
    twice_area += cross;
    cx += (p.x() + q.x()) * cross;
    cy += (p.y() + q.y()) * cross;
  }
  return o + Eigen::Vector2d(cx, cy) / (3 * twice_area);
}

Eigen::Vector2d MonteCarloCentroid(const Polygon& polygon, int samples, std::mt19937_64& rng) {
  Eigen::Vector2d lo = polygon.front(), hi = polygon.front();
  for (const auto& v : polygon) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y());
  Eigen::Vector2d sum(0, 0);
  int kept = 0;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    if (ContainsEvenOdd(polygon, p)) {
      sum += p;
      ++kept;
    }
  }
  if (kept == 0) {
    Eigen::Vector2d mean(0, 0);
    for (const auto& v : polygon) mean += v;
    return mean / static_cast<double>(polygon.size());
  }
  return sum / kept;
}

bool ContainsEvenOdd(const Polygon& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const auto& a = polygon[i];
    const auto& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& v,
                            const Eigen::Vector2d& w) {
  const Eigen::Vector2d vw = w - v;
  const double len2 = vw.squaredNorm();
  if (len2 == 0) return (p - v).norm();
  const double t = (p - v).dot(vw) / len2;  // eq. 2.3
  if (t < 0) return (p - v).norm();
  if (t > 1) return (p - w).norm();
  return (p - (v + t * vw)).norm();  // eq. 2.4
}

double PointPolygonDistance(const Polygon& polygon, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    best = std::min(best, PointSegmentDistance(p, polygon[i], polygon[(i + 1) % n]));
  }
  return best;
}

Eigen::Vector2d NearestOnBoundary(const Polygon& polygon, const Eigen::Vector2d& p) {
  Eigen::Vector2d best = polygon.front();
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    const double len2 = (b - a).squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + t * (b - a);
    if ((q - p).norm() < best_d) best_d = (q - p).norm(), best = q;
  }
  return best;
}

}  // namespace seekd::maps
