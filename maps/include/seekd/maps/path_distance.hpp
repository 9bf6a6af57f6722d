#pragma once
// Shortest path lengths on a costmap: 8-connected Dijkstra, one search per source. Step costs
// are the octile ones, 1 and sqrt(2) cells, with sqrt(2) taken as 239/169 (relative error
// 1.7e-6) so that the search can use a bucket queue (Dial's algorithm) instead of a heap.
// Diagonal steps do not cut the corner of a blocked cell.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "seekd/maps/costmap.hpp"

namespace seekd::maps {

// Optional early stops for a DistanceField search.
struct SearchHooks {
  // Called when target k (index into the targets given) is settled at `distance_m`. Return true
  // to stop the search.
  std::function<bool(size_t k, double distance_m)> on_target;
  // Called with the path length of each settled cell, m, in non-decreasing order. Return true
  // to stop the search.
  std::function<bool(double radius_m)> on_radius;
};

// Buffers for searches on one costmap, reused so that a search costs what it visits rather
// than the size of the map. One workspace serves one live DistanceField at a time: a new search
// on it invalidates the previous field (whose queries then return nullopt).
class SearchWorkspace {
 public:
  explicit SearchWorkspace(const Costmap& costmap);

 private:
  friend class DistanceField;
  friend class DistanceTable;
  std::uint32_t NextGeneration();
  std::vector<std::uint32_t> seen_;      // generation in which the cell got a tentative distance
  std::vector<std::uint32_t> settled_;   // generation in which the cell was settled
  std::vector<std::uint32_t> target_;    // generation in which the cell holds a target
  std::vector<std::uint32_t> distance_;  // units of 1/169 cell
  std::vector<std::int32_t> parent_;     // padded index of the previous cell
  std::uint32_t generation_ = 0;
};

// Path lengths from one source to the cells a search settled, m.
class DistanceField {
 public:
  // Searches from `source` (a map-frame point) until every reachable cell is settled or, when
  // `targets` is not empty, until all targets are settled (or a hook says stop). The field is
  // empty (source_valid() false) when the source is off the map or blocked. Without a
  // workspace the field makes its own.
  DistanceField(const Costmap& costmap, const Eigen::Vector2d& source,
                const std::vector<Eigen::Vector2d>& targets = {}, const SearchHooks& hooks = {},
                std::shared_ptr<SearchWorkspace> workspace = nullptr);

  // Path length to the point's cell, m, when that cell was settled; nullopt when it is
  // unreachable, blocked, off the map or was not reached before the search stopped.
  std::optional<double> To(const Eigen::Vector2d& p_map) const;
  // The path to the point as cell centres from the source to the point; empty if not reached.
  std::vector<Eigen::Vector2d> PathTo(const Eigen::Vector2d& p_map) const;
  bool source_valid() const { return source_valid_; }
  // Cells settled by the search.
  size_t settled() const { return settled_count_; }

 private:
  friend class DistanceTable;
  std::optional<std::int64_t> PaddedIndex(const Eigen::Vector2d& p_map) const;
  bool Settled(std::int64_t i) const { return ws_->settled_[i] == generation_; }
  // The targets' cells marked in the workspace: padded index -> target (several targets may
  // share a cell; a target off the map or in an obstacle has none).
  std::unordered_multimap<std::int64_t, size_t> MarkTargets(
      const std::vector<Eigen::Vector2d>& targets);
  // Dial's algorithm from padded cell `source` until every target is settled, a hook stops it
  // or no cell is left.
  void Search(std::int32_t source, const std::vector<Eigen::Vector2d>& targets,
              const SearchHooks& hooks);

  const Costmap& costmap_;
  std::shared_ptr<SearchWorkspace> ws_;
  std::uint32_t generation_ = 0;
  bool source_valid_ = false;
  int padded_width_ = 0;
  double metres_per_unit_ = 0;
  size_t settled_count_ = 0;
};

// A field's lengths kept after its search, exactly as the field gives them (a DistanceField's
// live in a workspace the next search reuses): for fields asked for again and again.
class DistanceTable {
 public:
  explicit DistanceTable(const DistanceField& field);
  std::optional<double> To(const Eigen::Vector2d& p_map) const;
  std::size_t bytes() const { return units_.size() * sizeof(std::uint32_t); }

 private:
  static constexpr std::uint32_t kNotSettled = 0xffffffffu;
  const Costmap& costmap_;
  int padded_width_;
  double metres_per_unit_;
  std::vector<std::uint32_t> units_;  // by padded index; kNotSettled where the search did not
};

// Symmetric matrix of path lengths between points, m; one search per source point.
class DistanceMatrix {
 public:
  DistanceMatrix(const Costmap& costmap, const std::vector<Eigen::Vector2d>& points);
  size_t size() const { return n_; }
  // nullopt when j cannot be reached from i.
  std::optional<double> at(size_t i, size_t j) const {
    const double d = d_[i * n_ + j];
    return std::isfinite(d) ? std::optional<double>(d) : std::nullopt;
  }

 private:
  size_t n_;
  std::vector<double> d_;
};

}  // namespace seekd::maps
