#include "seekd/maps/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace seekd::maps {
namespace {

constexpr double kMinArea = 1e-6;  // m^2: below this a polygon counts as having no area

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

int Orientation(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double c = Cross(o, a, b);
  const double scale = std::max({1.0, (a - o).squaredNorm(), (b - o).squaredNorm()});
  if (std::abs(c) <= 1e-12 * scale) return 0;
  return c > 0 ? 1 : -1;
}

bool OnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return p.x() >= std::min(a.x(), b.x()) - 1e-12 && p.x() <= std::max(a.x(), b.x()) + 1e-12 &&
         p.y() >= std::min(a.y(), b.y()) - 1e-12 && p.y() <= std::max(a.y(), b.y()) + 1e-12;
}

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

bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const int o1 = Orientation(a, b, c), o2 = Orientation(a, b, d);
  const int o3 = Orientation(c, d, a), o4 = Orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && OnSegment(a, b, c)) return true;
  if (o2 == 0 && OnSegment(a, b, d)) return true;
  if (o3 == 0 && OnSegment(c, d, a)) return true;
  if (o4 == 0 && OnSegment(c, d, b)) return true;
  return false;
}

Status ValidatePolygon(const Polygon& polygon, const GridInfo* grid) {
  for (size_t i = 0; i < polygon.size(); ++i) {
    if (!std::isfinite(polygon[i].x()) || !std::isfinite(polygon[i].y())) {
      return Status::InvalidArgument("polygon vertex " + std::to_string(i) +
                                     " has a non-finite coordinate");
    }
  }
  if (polygon.size() < 3) {
    return Status::InvalidArgument("polygon needs at least 3 distinct vertices, got " +
                                   std::to_string(polygon.size()));
  }
  if (grid != nullptr) {
    for (size_t i = 0; i < polygon.size(); ++i) {
      if (!grid->Contains(polygon[i])) {
        return Status::InvalidArgument("polygon vertex " + std::to_string(i) + " " +
                                       Fmt(polygon[i]) + " lies outside the map");
      }
    }
  }
  bool collinear = true;
  for (size_t i = 2; i < polygon.size() && collinear; ++i) {
    collinear = Orientation(polygon[0], polygon[1], polygon[i]) == 0;
  }
  if (collinear) {
    return Status::InvalidArgument("polygon has zero area (its vertices are collinear)");
  }
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % n];
    for (size_t j = i + 1; j < n; ++j) {
      const auto& c = polygon[j];
      const auto& d = polygon[(j + 1) % n];
      const bool neighbours = j == i + 1 || (i == 0 && j == n - 1);
      if (neighbours) {
        // Neighbours share one vertex; they must not fold back onto each other.
        const Eigen::Vector2d& shared = (j == i + 1) ? b : a;
        const Eigen::Vector2d& p = (j == i + 1) ? a : b;
        const Eigen::Vector2d& q = (j == i + 1) ? d : c;
        if (Orientation(shared, p, q) == 0 && (p - shared).dot(q - shared) > 0) {
          return Status::InvalidArgument("polygon is self-intersecting: edges " +
                                         std::to_string(i) + " and " + std::to_string(j) +
                                         " overlap");
        }
        continue;
      }
      if (SegmentsIntersect(a, b, c, d)) {
        return Status::InvalidArgument("polygon is self-intersecting: edge " + std::to_string(i) +
                                       " " + Fmt(a) + "-" + Fmt(b) + " meets edge " +
                                       std::to_string(j) + " " + Fmt(c) + "-" + Fmt(d));
      }
    }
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

}  // namespace seekd::maps
