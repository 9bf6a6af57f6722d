#include "seekd/maps/path_distance.hpp"

#include <algorithm>
#include <array>
#include <unordered_map>

namespace seekd::maps {
namespace {

constexpr std::uint32_t kStraight = 169;  // one cell
constexpr std::uint32_t kDiagonal = 239;  // sqrt(2) cells, to 1.7e-6
constexpr std::uint32_t kRing = kDiagonal + 1;

}  // namespace

SearchWorkspace::SearchWorkspace(const Costmap& costmap) {
  const size_t n = costmap.PaddedFree().size();
  seen_.assign(n, 0);
  settled_.assign(n, 0);
  target_.assign(n, 0);
  distance_.assign(n, 0);
  parent_.assign(n, -1);
}

std::uint32_t SearchWorkspace::NextGeneration() {
  if (++generation_ == 0) {  // wrapped: forget every stamp
    std::fill(seen_.begin(), seen_.end(), 0);
    std::fill(settled_.begin(), settled_.end(), 0);
    std::fill(target_.begin(), target_.end(), 0);
    generation_ = 1;
  }
  return generation_;
}

std::optional<std::int64_t> DistanceField::PaddedIndex(const Eigen::Vector2d& p_map) const {
  const auto c = costmap_.CellAt(p_map);
  if (!c) return std::nullopt;
  return static_cast<std::int64_t>(c->row + 1) * padded_width_ + (c->col + 1);
}

DistanceField::DistanceField(const Costmap& costmap, const Eigen::Vector2d& source,
                             const std::vector<Eigen::Vector2d>& targets, const SearchHooks& hooks,
                             std::shared_ptr<SearchWorkspace> workspace)
    : costmap_(costmap),
      ws_(workspace ? std::move(workspace) : std::make_shared<SearchWorkspace>(costmap)) {
  padded_width_ = costmap.width() + 2;
  metres_per_unit_ = costmap.info().resolution / kStraight;
  generation_ = ws_->NextGeneration();
  const auto start = costmap.CellAt(source);
  if (!start || !costmap.IsFree(*start)) return;
  source_valid_ = true;
  Search(static_cast<std::int32_t>(*PaddedIndex(source)), targets, hooks);
}

std::unordered_multimap<std::int64_t, size_t> DistanceField::MarkTargets(
    const std::vector<Eigen::Vector2d>& targets) {
  const std::uint8_t* free = costmap_.PaddedFree().data();
  std::unordered_multimap<std::int64_t, size_t> cells;
  for (size_t k = 0; k < targets.size(); ++k) {
    const auto i = PaddedIndex(targets[k]);
    if (!i || !free[*i]) continue;
    ws_->target_[*i] = generation_;
    cells.emplace(*i, k);
  }
  return cells;
}

void DistanceField::Search(std::int32_t s, const std::vector<Eigen::Vector2d>& targets,
                           const SearchHooks& hooks) {
  const std::uint8_t* free = costmap_.PaddedFree().data();
  std::uint32_t* seen = ws_->seen_.data();
  std::uint32_t* settled = ws_->settled_.data();
  std::uint32_t* distance = ws_->distance_.data();
  std::int32_t* parent = ws_->parent_.data();
  const std::uint32_t gen = generation_;

  const auto target_cells = MarkTargets(targets);
  size_t targets_left = target_cells.size();
  const bool has_targets = !targets.empty();

  const std::int32_t pw = padded_width_;
  // Straight steps, then diagonals; for a diagonal, the two cells whose corners it passes.
  const std::array<std::int32_t, 8> step = {1, -1, pw, -pw, pw + 1, pw - 1, -pw + 1, -pw - 1};
  const std::array<std::int32_t, 8> side_x = {0, 0, 0, 0, 1, -1, 1, -1};
  const std::array<std::int32_t, 8> side_y = {0, 0, 0, 0, pw, pw, -pw, -pw};
  std::array<std::vector<std::int32_t>, kRing> buckets;
  seen[s] = gen;
  distance[s] = 0;
  parent[s] = -1;
  buckets[0].push_back(s);
  size_t queued = 1;
  bool stop = has_targets && targets_left == 0;
  for (std::uint32_t current = 0; queued > 0 && !stop; ++current) {
    auto& bucket = buckets[current % kRing];
    // Pushes go to later buckets only (every step costs at least kStraight < kRing).
    for (size_t b = 0; b < bucket.size() && !stop; ++b) {
      const std::int32_t i = bucket[b];
      --queued;
      if (settled[i] == gen || distance[i] != current) continue;  // stale entry
      settled[i] = gen;
      ++settled_count_;
      if (hooks.on_radius && hooks.on_radius(current * metres_per_unit_)) stop = true;
      if (has_targets && ws_->target_[i] == gen) {
        const auto range = target_cells.equal_range(i);
        for (auto it = range.first; it != range.second; ++it) {
          if (hooks.on_target && hooks.on_target(it->second, current * metres_per_unit_))
            stop = true;
          if (--targets_left == 0) stop = true;
        }
      }
      for (int k = 0; k < 8; ++k) {
        const std::int32_t j = i + step[k];
        if (!free[j] || settled[j] == gen) continue;
        if (k >= 4 && (!free[i + side_x[k]] || !free[i + side_y[k]])) continue;
        const std::uint32_t nd = current + (k < 4 ? kStraight : kDiagonal);
        if (seen[j] != gen || nd < distance[j]) {
          seen[j] = gen;
          distance[j] = nd;
          parent[j] = i;
          buckets[nd % kRing].push_back(j);
          ++queued;
        }
      }
    }
    bucket.clear();
  }
}

std::optional<double> DistanceField::To(const Eigen::Vector2d& p_map) const {
  if (!source_valid_) return std::nullopt;
  const auto i = PaddedIndex(p_map);
  if (!i || !Settled(*i)) return std::nullopt;
  return ws_->distance_[*i] * metres_per_unit_;
}

DistanceTable::DistanceTable(const DistanceField& field)
    : costmap_(field.costmap_),
      padded_width_(field.padded_width_),
      metres_per_unit_(field.metres_per_unit_),
      units_(field.ws_->distance_.size(), kNotSettled) {
  if (!field.source_valid_) return;
  for (std::size_t i = 0; i < units_.size(); ++i) {
    if (field.Settled(static_cast<std::int64_t>(i))) units_[i] = field.ws_->distance_[i];
  }
}

std::optional<double> DistanceTable::To(const Eigen::Vector2d& p_map) const {
  const auto c = costmap_.CellAt(p_map);
  if (!c) return std::nullopt;
  const auto i = static_cast<std::size_t>(c->row + 1) * padded_width_ + (c->col + 1);
  if (units_[i] == kNotSettled) return std::nullopt;
  return units_[i] * metres_per_unit_;
}

std::vector<Eigen::Vector2d> DistanceField::PathTo(const Eigen::Vector2d& p_map) const {
  std::vector<Eigen::Vector2d> path;
  if (!To(p_map)) return path;
  std::int64_t index = *PaddedIndex(p_map);
  while (index >= 0) {
    const int col = static_cast<int>(index % padded_width_) - 1;
    const int row = static_cast<int>(index / padded_width_) - 1;
    path.push_back(costmap_.Centre({col, row}));
    index = ws_->parent_[index];
  }
  std::reverse(path.begin(), path.end());
  return path;
}

DistanceMatrix::DistanceMatrix(const Costmap& costmap, const std::vector<Eigen::Vector2d>& points)
    : n_(points.size()),
      d_(points.size() * points.size(), std::numeric_limits<double>::infinity()) {
  auto workspace = std::make_shared<SearchWorkspace>(costmap);
  for (size_t i = 0; i < n_; ++i) {
    const auto cell = costmap.CellAt(points[i]);
    if (cell && costmap.IsFree(*cell)) d_[i * n_ + i] = 0.0;
    if (i + 1 == n_) break;
    // Only the points after i are needed: the matrix is symmetric.
    std::vector<Eigen::Vector2d> targets(points.begin() + static_cast<long>(i) + 1, points.end());
    const DistanceField field(costmap, points[i], targets, {}, workspace);
    for (size_t j = i + 1; j < n_; ++j) {
      const auto d = field.To(points[j]);
      d_[i * n_ + j] = d_[j * n_ + i] = d ? *d : std::numeric_limits<double>::infinity();
    }
  }
}

}  // namespace seekd::maps
