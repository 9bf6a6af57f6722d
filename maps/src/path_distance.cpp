#include "seekd/maps/path_distance.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

namespace seekd::maps {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

DistanceField::DistanceField(const Costmap& costmap, const Eigen::Vector2d& source,
                             const std::vector<Eigen::Vector2d>& targets)
    : costmap_(costmap) {
  const auto start = costmap.CellAt(source);
  if (!start || !costmap.IsFree(*start)) return;
  source_valid_ = true;
  const size_t n = static_cast<size_t>(costmap.width()) * costmap.height();
  distance_.assign(n, kInf);
  parent_.assign(n, -1);

  std::vector<std::uint8_t> is_target;
  size_t targets_left = 0;
  if (!targets.empty()) {
    is_target.assign(n, 0);
    for (const auto& t : targets) {
      const auto c = costmap.CellAt(t);
      if (c && costmap.IsFree(*c) && !is_target[costmap.Index(*c)]) {
        is_target[costmap.Index(*c)] = 1;
        ++targets_left;
      }
    }
  }

  const float res = static_cast<float>(costmap.info().resolution);
  const float diag = res * static_cast<float>(M_SQRT2);
  struct Entry {
    float d;
    std::int32_t index;
    bool operator>(const Entry& o) const { return d > o.d; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const auto s = static_cast<std::int32_t>(costmap.Index(*start));
  distance_[s] = 0;
  open.push({0, s});
  const int w = costmap.width(), h = costmap.height();
  static constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    if (e.d > distance_[e.index]) continue;
    if (!is_target.empty() && is_target[e.index]) {
      is_target[e.index] = 0;
      if (--targets_left == 0) break;
    }
    const int col = e.index % w, row = e.index / w;
    for (int k = 0; k < 8; ++k) {
      const int nc = col + kDc[k], nr = row + kDr[k];
      if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
      const Cell next{nc, nr};
      if (!costmap.IsFree(next)) continue;
      // A diagonal step must not cut the corner of a blocked cell.
      if (k >= 4 && (!costmap.IsFree({nc, row}) || !costmap.IsFree({col, nr}))) continue;
      const auto ni = static_cast<std::int32_t>(static_cast<size_t>(nr) * w + nc);
      const float nd = e.d + (k < 4 ? res : diag);
      if (nd < distance_[ni]) {
        distance_[ni] = nd;
        parent_[ni] = e.index;
        open.push({nd, ni});
      }
    }
  }
}

std::optional<double> DistanceField::To(const Eigen::Vector2d& p_map) const {
  if (!source_valid_) return std::nullopt;
  const auto c = costmap_.CellAt(p_map);
  if (!c) return std::nullopt;
  const float d = distance_[costmap_.Index(*c)];
  if (!std::isfinite(d)) return std::nullopt;
  return d;
}

std::vector<Eigen::Vector2d> DistanceField::PathTo(const Eigen::Vector2d& p_map) const {
  std::vector<Eigen::Vector2d> path;
  if (!To(p_map)) return path;
  auto index = static_cast<std::int32_t>(costmap_.Index(*costmap_.CellAt(p_map)));
  while (index >= 0) {
    path.push_back(costmap_.Centre(costmap_.CellOf(static_cast<size_t>(index))));
    index = parent_[index];
  }
  std::reverse(path.begin(), path.end());
  return path;
}

DistanceMatrix::DistanceMatrix(const Costmap& costmap, const std::vector<Eigen::Vector2d>& points)
    : n_(points.size()), d_(points.size() * points.size(), std::numeric_limits<double>::infinity()) {
  for (size_t i = 0; i < n_; ++i) {
    d_[i * n_ + i] = costmap.CellAt(points[i]) && costmap.IsFree(*costmap.CellAt(points[i]))
                         ? 0.0
                         : std::numeric_limits<double>::infinity();
    if (i + 1 == n_) break;
    // Only the points after i are needed: the matrix is symmetric.
    std::vector<Eigen::Vector2d> targets(points.begin() + static_cast<long>(i) + 1, points.end());
    const DistanceField field(costmap, points[i], targets);
    for (size_t j = i + 1; j < n_; ++j) {
      const auto d = field.To(points[j]);
      d_[i * n_ + j] = d_[j * n_ + i] = d ? *d : std::numeric_limits<double>::infinity();
    }
  }
}

}  // namespace seekd::maps
