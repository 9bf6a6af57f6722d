#include "seekd/planner/path_oracle.hpp"

namespace seekd::planner {

std::vector<std::optional<double>> PathOracle::From(const Eigen::Vector2d& from,
                                                    const std::vector<Eigen::Vector2d>& to) {
  last_field_ = std::make_unique<maps::DistanceField>(costmap_, from, to);
  last_source_ = from;
  std::vector<std::optional<double>> out;
  out.reserve(to.size());
  for (const auto& p : to) out.push_back(last_field_->To(p));
  return out;
}

std::vector<Eigen::Vector2d> PathOracle::Route(const Eigen::Vector2d& from,
                                               const Eigen::Vector2d& to) {
  if (!last_source_ || *last_source_ != from) {
    last_field_ = std::make_unique<maps::DistanceField>(costmap_, from,
                                                        std::vector<Eigen::Vector2d>{to});
    last_source_ = from;
  }
  auto path = last_field_->PathTo(to);
  if (path.empty()) return {from, to};
  path.front() = from;
  path.back() = to;
  return path;
}

}  // namespace seekd::planner
