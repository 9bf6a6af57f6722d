#pragma once
// Shortest path lengths on a costmap: 8-connected Dijkstra with octile step costs (1 and sqrt(2)
// cells), one search per source.

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "seekd/maps/costmap.hpp"

namespace seekd::maps {

// Path lengths from one source to every cell, m; +inf where unreachable.
class DistanceField {
 public:
  // Searches from `source` (a map-frame point) until every cell is settled or, when `targets`
  // is not empty, until all targets are settled. An empty field when the source is off the map
  // or blocked.
  DistanceField(const Costmap& costmap, const Eigen::Vector2d& source,
                const std::vector<Eigen::Vector2d>& targets = {});

  // Path length to the point's cell, m; nullopt when unreachable, blocked or off the map.
  std::optional<double> To(const Eigen::Vector2d& p_map) const;
  // The path to the point as cell centres from the source to the point; empty if unreachable.
  std::vector<Eigen::Vector2d> PathTo(const Eigen::Vector2d& p_map) const;
  bool source_valid() const { return source_valid_; }

 private:
  const Costmap& costmap_;
  bool source_valid_ = false;
  std::vector<float> distance_;    // m
  std::vector<std::int32_t> parent_;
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
