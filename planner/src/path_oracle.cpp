#include "seekd/planner/path_oracle.hpp"

#include <algorithm>
#include <numeric>

namespace seekd::planner {

PathOracle::PathOracle(const maps::Costmap& costmap) : costmap_(costmap) {}

void PathOracle::Search(const Eigen::Vector2d& from, const std::vector<Eigen::Vector2d>& targets,
                        const maps::SearchHooks& hooks) {
  // Made on first use: an oracle that is never asked costs nothing.
  if (!workspace_) workspace_ = std::make_shared<maps::SearchWorkspace>(costmap_);
  last_field_.reset();  // the workspace serves one field at a time
  last_field_ = std::make_unique<maps::DistanceField>(costmap_, from, targets, hooks, workspace_);
  last_source_ = from;
  settled_cells_ += last_field_->settled();
}

std::vector<std::optional<double>> PathOracle::From(const Eigen::Vector2d& from,
                                                    const std::vector<Eigen::Vector2d>& to) {
  Search(from, to, {});
  std::vector<std::optional<double>> out;
  out.reserve(to.size());
  for (const auto& p : to) out.push_back(last_field_->To(p));
  return out;
}

std::vector<GroupNearest> PathOracle::NearestPerGroup(const Eigen::Vector2d& from,
                                                      const std::vector<Eigen::Vector2d>& points,
                                                      const std::vector<size_t>& group_of,
                                                      size_t groups,
                                                      const std::vector<double>* bonus) {
  std::vector<GroupNearest> out(groups);
  // Groups by bonus, highest first; `next` skips the ones already reached.
  std::vector<size_t> by_bonus(groups);
  std::iota(by_bonus.begin(), by_bonus.end(), 0);
  if (bonus != nullptr) {
    std::stable_sort(by_bonus.begin(), by_bonus.end(),
                     [&](size_t a, size_t b) { return (*bonus)[a] > (*bonus)[b]; });
  }
  size_t next = 0;
  size_t reached = 0;
  double farthest_reached = 0;  // m
  bool have_best = false;
  double best = 0;
  bool stopped_by_bound = false;
  maps::SearchHooks hooks;
  hooks.on_target = [&](size_t k, double d) {
    GroupNearest& g = out[group_of[k]];
    if (g.point) {
      // Ties go to the lower index, as in the unpruned measure.
      if (d == g.distance_m && k < *g.point) g.point = k;
      return false;
    }
    g.point = k;
    g.distance_m = d;
    farthest_reached = d;
    ++reached;
    if (bonus != nullptr) {
      const double value = (*bonus)[group_of[k]] - d;
      if (!have_best || value > best) best = value;
      have_best = true;
    }
    return false;
  };
  // Stops are decided only once the search has moved past the distance of every group reached,
  // so that points tied with a group's nearest are all seen.
  hooks.on_radius = [&](double radius) {
    if (reached == 0 || radius <= farthest_reached) return false;
    if (reached == groups) return true;
    if (bonus == nullptr) return false;
    while (next < by_bonus.size() && out[by_bonus[next]].point) ++next;
    // Every unreached group is at least `radius` away: its value is at most bonus - radius.
    if (best > (*bonus)[by_bonus[next]] - radius) {
      stopped_by_bound = true;
      return true;
    }
    return false;
  };
  Search(from, points, hooks);
  if (stopped_by_bound) {
    for (auto& g : out) g.pruned = !g.point;
  }
  return out;
}

std::vector<Eigen::Vector2d> PathOracle::Route(const Eigen::Vector2d& from,
                                               const Eigen::Vector2d& to) {
  if (!last_source_ || *last_source_ != from || !last_field_->To(to)) {
    Search(from, {to}, {});
  }
  auto path = last_field_->PathTo(to);
  if (path.empty()) return {from, to};
  path.front() = from;
  path.back() = to;
  return path;
}

}  // namespace seekd::planner
