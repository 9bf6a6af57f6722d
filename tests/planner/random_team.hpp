#pragma once
// A random team instance for the team planner's tests and benchmark.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "seekd/planner/team.hpp"

namespace seekd::planner {

// n locations at random points in a 10 x 8 m home; each robot starts at its own random point,
// drives at its own speed and searches at its own pace.
inline TeamInstance RandomTeam(size_t n, size_t robots, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector2d> at;
  TeamInstance in;
  for (size_t i = 0; i < n; ++i) {
    at.emplace_back(10 * u(rng), 8 * u(rng));
    in.probability.push_back(u(rng) < 0.15 ? 0.0 : u(rng));
  }
  for (size_t r = 0; r < robots; ++r) {
    const Eigen::Vector2d start(10 * u(rng), 8 * u(rng));
    const double speed = 0.25 + 0.3 * u(rng), pace = 0.7 + 0.6 * u(rng);
    RobotTimes t;
    t.travel_s.resize((n + 1) * (n + 1));
    for (size_t a = 0; a <= n; ++a) {
      for (size_t b = 0; b <= n; ++b) {
        const Eigen::Vector2d pa = a == 0 ? start : at[a - 1], pb = b == 0 ? start : at[b - 1];
        t.travel_s[a * (n + 1) + b] = (pa - pb).norm() / speed;
      }
    }
    for (size_t i = 0; i < n; ++i) t.search_s.push_back(pace * (8 + 30 * u(rng)));
    in.robots.push_back(std::move(t));
  }
  return in;
}

}  // namespace seekd::planner
