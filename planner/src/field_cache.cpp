#include "seekd/planner/field_cache.hpp"

namespace seekd::planner {

FieldCache::FieldCache(std::shared_ptr<const maps::Costmap> costmap, std::size_t max_bytes)
    : costmap_(std::move(costmap)), max_bytes_(max_bytes) {}

std::shared_ptr<const maps::DistanceTable> FieldCache::From(
    const Eigen::Vector2d& source, const std::shared_ptr<maps::SearchWorkspace>& workspace) {
  const Key key{source.x(), source.y()};
  {
    std::scoped_lock lock(mutex_);
    if (auto it = tables_.find(key); it != tables_.end()) {
      order_.splice(order_.end(), order_, it->second.second);
      ++hits_;
      return it->second.first;
    }
  }
  // Searched outside the lock: two plans may both search a new source; the first one kept wins.
  auto table = std::make_shared<const maps::DistanceTable>(
      maps::DistanceField(*costmap_, source, {}, {}, workspace));
  std::scoped_lock lock(mutex_);
  if (auto it = tables_.find(key); it != tables_.end()) return it->second.first;
  order_.push_back(key);
  tables_.emplace(key, std::make_pair(table, std::prev(order_.end())));
  bytes_ += table->bytes();
  while (bytes_ > max_bytes_ && order_.size() > 1) {
    auto oldest = tables_.find(order_.front());
    bytes_ -= oldest->second.first->bytes();
    tables_.erase(oldest);
    order_.pop_front();
  }
  return table;
}

std::size_t FieldCache::hits() const {
  std::scoped_lock lock(mutex_);
  return hits_;
}

std::vector<std::optional<double>> CachedPathOracle::From(const Eigen::Vector2d& from,
                                                          const std::vector<Eigen::Vector2d>& to) {
  if (!workspace_) workspace_ = std::make_shared<maps::SearchWorkspace>(cache_->costmap());
  const auto table = cache_->From(from, workspace_);
  std::vector<std::optional<double>> out;
  out.reserve(to.size());
  for (const auto& p : to) out.push_back(table->To(p));
  return out;
}

}  // namespace seekd::planner
