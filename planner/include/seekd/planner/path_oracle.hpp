#pragma once
// Path length on the inflated costmap as the greedy planner's distance.

#include <memory>
#include <optional>

#include "seekd/maps/costmap.hpp"
#include "seekd/maps/path_distance.hpp"
#include "seekd/planner/greedy.hpp"

namespace seekd::planner {

// One Dijkstra per source point, stopped once all targets are settled; the last field is kept
// so that Route() after From() from the same point costs nothing.
class PathOracle final : public DistanceOracle {
 public:
  explicit PathOracle(const maps::Costmap& costmap) : costmap_(costmap) {}
  std::vector<std::optional<double>> From(const Eigen::Vector2d& from,
                                          const std::vector<Eigen::Vector2d>& to) override;
  std::vector<Eigen::Vector2d> Route(const Eigen::Vector2d& from, const Eigen::Vector2d& to) override;

 private:
  const maps::Costmap& costmap_;
  std::optional<Eigen::Vector2d> last_source_;
  std::unique_ptr<maps::DistanceField> last_field_;
};

}  // namespace seekd::planner
