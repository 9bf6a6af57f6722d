#pragma once
// Distance fields are deterministic for a costmap and a source, and plans ask for the same
// ones again and again (from each location's viewpoints): FieldCache keeps them, and
// CachedPathOracle answers From() with them.

#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

#include "seekd/planner/path_oracle.hpp"

namespace seekd::planner {

// Full fields of one costmap by source, least recently used dropped past `max_bytes`.
// Thread-safe; it keeps the costmap alive.
class FieldCache {
 public:
  FieldCache(std::shared_ptr<const maps::Costmap> costmap, std::size_t max_bytes);
  // The field from `source`, searched on `workspace` when it is not kept.
  std::shared_ptr<const maps::DistanceTable> From(
      const Eigen::Vector2d& source, const std::shared_ptr<maps::SearchWorkspace>& workspace);
  const maps::Costmap& costmap() const { return *costmap_; }
  std::size_t hits() const;

 private:
  using Key = std::pair<double, double>;
  std::shared_ptr<const maps::Costmap> costmap_;
  const std::size_t max_bytes_;
  mutable std::mutex mutex_;
  std::list<Key> order_;  // least recently used first
  std::map<Key, std::pair<std::shared_ptr<const maps::DistanceTable>, std::list<Key>::iterator>>
      tables_;
  std::size_t bytes_ = 0;
  std::size_t hits_ = 0;
};

// A PathOracle whose From() comes from the cache; the rest (pruned nearest searches and
// routes, which depend on more than the source) are the PathOracle's.
class CachedPathOracle final : public DistanceOracle {
 public:
  explicit CachedPathOracle(std::shared_ptr<FieldCache> cache)
      : cache_(std::move(cache)), path_(cache_->costmap()) {}
  std::vector<std::optional<double>> From(const Eigen::Vector2d& from,
                                          const std::vector<Eigen::Vector2d>& to) override;
  std::vector<GroupNearest> NearestPerGroup(const Eigen::Vector2d& from,
                                            const std::vector<Eigen::Vector2d>& points,
                                            const std::vector<size_t>& group_of, size_t groups,
                                            const std::vector<double>* bonus) override {
    return path_.NearestPerGroup(from, points, group_of, groups, bonus);
  }
  std::vector<Eigen::Vector2d> Route(const Eigen::Vector2d& from,
                                     const Eigen::Vector2d& to) override {
    return path_.Route(from, to);
  }

 private:
  std::shared_ptr<FieldCache> cache_;
  PathOracle path_;
  std::shared_ptr<maps::SearchWorkspace> workspace_;
};

}  // namespace seekd::planner
