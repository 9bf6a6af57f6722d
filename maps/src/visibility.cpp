#include "seekd/maps/visibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace seekd::maps {
namespace {

constexpr double kEps = 1e-9;

// Where the segment a -> b meets the segment c -> d, as a fraction of a -> b; nullopt when they
// do not meet or are parallel.
std::optional<double> Crossing(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                               const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  const Eigen::Vector2d r = b - a, s = d - c, ca = c - a;
  const double denom = r.x() * s.y() - r.y() * s.x();
  if (std::abs(denom) < kEps) return std::nullopt;
  const double t = (ca.x() * s.y() - ca.y() * s.x()) / denom;
  const double u = (ca.x() * r.y() - ca.y() * r.x()) / denom;
  if (t < 0 || t > 1 || u < 0 || u > 1) return std::nullopt;
  return t;
}

// Within range and both fields of view, and looked down at steeply enough.
bool InView(const CameraModel& camera, const Pose2D& viewpoint, double pitch_rad,
            const Eigen::Vector3d& eye, const Eigen::Vector3d& q) {
  const Eigen::Vector3d d = q - eye;
  if (d.norm() > camera.range_m) return false;
  const double elevation = std::atan2(-d.z(), d.head<2>().norm());
  if (elevation < camera.min_elevation_rad) return false;
  if (std::abs(elevation - pitch_rad) > camera.vertical_fov_rad / 2) return false;
  const double bearing = std::remainder(std::atan2(d.y(), d.x()) - viewpoint.yaw, 2 * M_PI);
  return std::abs(bearing) <= camera.horizontal_fov_rad / 2;
}

// True when a level above `index` lies across the sight line from q up to the eye.
bool UnderALevel(const LevelStack& levels, std::size_t index, const Eigen::Vector3d& q,
                 const Eigen::Vector3d& eye) {
  for (std::size_t j = index + 1; j < levels.size(); ++j) {
    const double z = levels[j].height_m;
    if (eye.z() <= z) continue;
    const double s = (z - q.z()) / (eye.z() - q.z());
    const Eigen::Vector2d at = q.head<2>() + s * (eye.head<2>() - q.head<2>());
    if (ContainsEvenOdd(levels[j].polygon, at)) return true;
  }
  return false;
}

// True when the sight line from q leaves the space over level `index` through a closed side:
// the first side it crosses, below the level above (the top level has no walls).
bool ThroughAWall(const LevelStack& levels, std::size_t index, const Eigen::Vector3d& q,
                  const Eigen::Vector3d& eye) {
  const Level& level = levels[index];
  if (level.open_edges.empty() || index + 1 == levels.size()) return false;
  const std::size_t n = level.polygon.size();
  double first = std::numeric_limits<double>::infinity();
  bool closed = false;
  for (std::size_t i = 0; i < n; ++i) {
    const auto s =
        Crossing(q.head<2>(), eye.head<2>(), level.polygon[i], level.polygon[(i + 1) % n]);
    if (!s || *s <= kEps || *s >= first) continue;
    first = *s;
    closed = i < level.open_edges.size() && !level.open_edges[i];
  }
  return closed && q.z() + first * (eye.z() - q.z()) < levels[index + 1].height_m;
}

// Points of the polygon on a grid `spacing` apart (cell centres); its centroid when none.
std::vector<Eigen::Vector2d> SamplePoints(const Polygon& polygon, double spacing) {
  std::vector<Eigen::Vector2d> out;
  if (polygon.empty()) return out;
  Eigen::Vector2d lo = polygon.front(), hi = polygon.front();
  for (const auto& v : polygon) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  for (double x = lo.x() + spacing / 2; x < hi.x(); x += spacing) {
    for (double y = lo.y() + spacing / 2; y < hi.y(); y += spacing) {
      if (ContainsEvenOdd(polygon, {x, y})) out.emplace_back(x, y);
    }
  }
  if (out.empty()) out.push_back(Centroid(polygon));
  return out;
}

// The share of `points` seen, of `all` points of the level.
double ShareOf(const CameraModel& camera, const Pose2D& viewpoint, double pitch_rad,
               const LevelStack& levels, std::size_t index,
               const std::vector<Eigen::Vector2d>& points, std::size_t all) {
  if (all == 0) return 0;
  const auto seen = std::count_if(points.begin(), points.end(), [&](const Eigen::Vector2d& p) {
    return Sees(camera, viewpoint, pitch_rad, levels, index, p);
  });
  return static_cast<double>(seen) / static_cast<double>(all);
}

}  // namespace

std::string LevelName(std::size_t index, std::size_t count) {
  if (count <= 1) return "";
  if (index + 1 >= count) return "top";
  if (count == 2) return "lower shelf";
  if (index == 0) return "bottom shelf";
  if (count == 3) return "middle shelf";
  return "shelf " + std::to_string(index + 1) + " from the bottom";
}

std::string OnLevel(const std::string& level_name, const std::string& location_name) {
  if (level_name.empty()) return "on " + location_name;
  if (level_name == "top") return "on top of " + location_name;
  return "on the " + level_name + " of " + location_name;
}

std::size_t NearestLevel(const LevelStack& levels, double height_m) {
  std::size_t nearest = 0;
  for (std::size_t k = 1; k < levels.size(); ++k) {
    if (std::abs(levels[k].height_m - height_m) < std::abs(levels[nearest].height_m - height_m)) {
      nearest = k;
    }
  }
  return nearest;
}

bool Sees(const CameraModel& camera, const Pose2D& viewpoint, double pitch_rad,
          const LevelStack& levels, std::size_t index, const Eigen::Vector2d& p) {
  const Eigen::Vector3d eye(viewpoint.x, viewpoint.y, camera.mount_height_m);
  const Eigen::Vector3d q(p.x(), p.y(), levels[index].height_m);
  return InView(camera, viewpoint, pitch_rad, eye, q) && !UnderALevel(levels, index, q, eye) &&
         !ThroughAWall(levels, index, q, eye);
}

double SeenShare(const CameraModel& camera, const Pose2D& viewpoint, double pitch_rad,
                 const LevelStack& levels, std::size_t index, double spacing_m) {
  const auto points = SamplePoints(levels[index].polygon, spacing_m);
  return ShareOf(camera, viewpoint, pitch_rad, levels, index, points, points.size());
}

LevelStack LevelsOf(const LocationSpec& location) {
  if (location.levels.empty()) return {{location.height_m, location.polygon, {}}};
  LevelStack out;
  for (const auto& spec : location.levels) {
    Level level{spec.height_m, spec.polygon.empty() ? location.polygon : spec.polygon, {}};
    if (!spec.open_sides.empty()) {
      level.open_edges.assign(level.polygon.size(), false);
      for (const int side : spec.open_sides) {
        if (side >= 0 && static_cast<std::size_t>(side) < level.open_edges.size()) {
          level.open_edges[static_cast<std::size_t>(side)] = true;
        }
      }
    }
    out.push_back(std::move(level));
  }
  return out;
}

double StandOffToSeeUnder(const CameraModel& camera, const LevelStack& levels,
                          const Eigen::Vector2d& heading) {
  double needed = 0;
  for (std::size_t i = 0; i + 1 < levels.size(); ++i) {
    const double gap = levels[i + 1].height_m - levels[i].height_m;
    const double over = camera.mount_height_m - levels[i + 1].height_m;
    if (over <= 0 || gap <= 0 || levels[i].polygon.empty()) continue;
    double near = std::numeric_limits<double>::infinity(), far = -near;
    for (const auto& v : levels[i].polygon) {
      near = std::min(near, v.dot(heading));
      far = std::max(far, v.dot(heading));
    }
    const double depth = far - near;
    needed = std::max(needed, std::min(depth * over / gap, camera.range_m - depth));
  }
  return std::max(0.0, needed);
}

LevelCoverage::LevelCoverage(LevelStack levels, double spacing_m) : levels_(std::move(levels)) {
  for (const auto& level : levels_) {
    points_.push_back(SamplePoints(level.polygon, spacing_m));
    seen_.emplace_back(points_.back().size(), false);
  }
}

void LevelCoverage::Look(const CameraModel& camera, const Pose2D& viewpoint, double pitch_rad,
                         const ClearSight& clear) {
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    for (std::size_t k = 0; k < points_[i].size(); ++k) {
      if (seen_[i][k]) continue;
      seen_[i][k] = Sees(camera, viewpoint, pitch_rad, levels_, i, points_[i][k]) &&
                    (!clear || clear(viewpoint.xy(), points_[i][k]));
    }
  }
}

bool NothingBetween(const Costmap& costmap, const Polygon& piece, const Eigen::Vector2d& eye,
                    const Eigen::Vector2d& p) {
  const double step = costmap.info().resolution / 2;
  const double d = (p - eye).norm();
  for (double s = step; s < d; s += step) {
    const Eigen::Vector2d q = eye + s * (p - eye) / d;
    const auto cell = costmap.CellAt(q);
    if (!cell || !costmap.IsObstacle(*cell)) continue;
    if (!ContainsEvenOdd(piece, q) &&
        PointPolygonDistance(piece, q) >= 2 * costmap.info().resolution)
      return false;
  }
  return true;
}

double LevelCoverage::SeenShare(std::size_t level) const {
  const auto& seen = seen_.at(level);
  if (seen.empty()) return 0;
  return static_cast<double>(std::count(seen.begin(), seen.end(), true)) /
         static_cast<double>(seen.size());
}

bool LevelCoverage::Covered(double threshold) const {
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    if (SeenShare(i) < threshold) return false;
  }
  return true;
}

Look LevelCoverage::BestNewLook(const CameraModel& camera, const Pose2D& viewpoint,
                                std::size_t level, double pitch_step_rad,
                                const ClearSight& clear) const {
  const auto& points = points_.at(level);
  maps::Look best{camera.pitch_min_rad, 0};
  if (points.empty()) return best;
  std::vector<std::size_t> open;  // not seen yet, and not behind a wall from here
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!seen_[level][k] && (!clear || clear(viewpoint.xy(), points[k]))) open.push_back(k);
  }
  for (double pitch = camera.pitch_min_rad;; pitch += pitch_step_rad) {
    pitch = std::min(pitch, camera.pitch_max_rad);
    std::size_t fresh = 0;
    for (const std::size_t k : open) {
      if (Sees(camera, viewpoint, pitch, levels_, level, points[k])) ++fresh;
    }
    const double share = static_cast<double>(fresh) / static_cast<double>(points.size());
    if (share > best.share) best = {pitch, share};
    if (pitch >= camera.pitch_max_rad || pitch_step_rad <= 0) break;
  }
  return best;
}

Look BestLook(const CameraModel& camera, const Pose2D& viewpoint, const LevelStack& levels,
              std::size_t index, double pitch_step_rad, double spacing_m, const ClearSight& clear) {
  const auto all = SamplePoints(levels[index].polygon, spacing_m);
  std::vector<Eigen::Vector2d> points;  // those no wall hides from the viewpoint
  for (const auto& p : all) {
    if (!clear || clear(viewpoint.xy(), p)) points.push_back(p);
  }
  Look best{camera.pitch_min_rad, -1};
  for (double pitch = camera.pitch_min_rad;; pitch += pitch_step_rad) {
    pitch = std::min(pitch, camera.pitch_max_rad);
    const double share = ShareOf(camera, viewpoint, pitch, levels, index, points, all.size());
    if (share > best.share) best = {pitch, share};
    if (pitch >= camera.pitch_max_rad || pitch_step_rad <= 0) break;
  }
  return best;
}

}  // namespace seekd::maps
