#pragma once
// Path length on the inflated costmap as the greedy planner's distance.

#include <memory>
#include <optional>

#include "seekd/maps/costmap.hpp"
#include "seekd/maps/path_distance.hpp"
#include "seekd/planner/greedy.hpp"

namespace seekd::planner {

// One Dijkstra per query on a reused workspace. NearestPerGroup stops as soon as no location
// left unreached can beat the best bonus - distance found (every unreached one is at least the
// search radius away), so a greedy step searches the neighbourhood it needs, not the whole map.
// The last search is kept so that Route() from the same point costs nothing.
class PathOracle final : public DistanceOracle {
 public:
  explicit PathOracle(const maps::Costmap& costmap);
  std::vector<std::optional<double>> From(const Eigen::Vector2d& from,
                                          const std::vector<Eigen::Vector2d>& to) override;
  std::vector<GroupNearest> NearestPerGroup(const Eigen::Vector2d& from,
                                            const std::vector<Eigen::Vector2d>& points,
                                            const std::vector<size_t>& group_of, size_t groups,
                                            const std::vector<double>* bonus) override;
  std::vector<Eigen::Vector2d> Route(const Eigen::Vector2d& from,
                                     const Eigen::Vector2d& to) override;
  // Cells settled by all searches so far (a measure of the work done).
  size_t settled_cells() const { return settled_cells_; }

 private:
  void Search(const Eigen::Vector2d& from, const std::vector<Eigen::Vector2d>& targets,
              const maps::SearchHooks& hooks);

  const maps::Costmap& costmap_;
  std::shared_ptr<maps::SearchWorkspace> workspace_;
  std::optional<Eigen::Vector2d> last_source_;
  std::unique_ptr<maps::DistanceField> last_field_;
  size_t settled_cells_ = 0;
};

}  // namespace seekd::planner
