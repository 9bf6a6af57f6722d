#include "seekd/planner/team.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace seekd::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-9;
constexpr int kExactShare = 10;  // a robot's share is re-ordered exactly up to this size
constexpr int kRestarts = 50;    // shuffled insertion orders tried after the first
constexpr std::uint64_t kRestartSeed = 1;

bool Reaches(const TeamInstance& in, size_t r, size_t i) {
  return std::isfinite(in.robots[r].travel_s[i + 1]);  // row 0: from the start
}

// The locations worth planning: some probability, and some robot that reaches them.
std::vector<size_t> Plannable(const TeamInstance& in) {
  std::vector<size_t> out;
  for (size_t i = 0; i < in.size(); ++i) {
    if (!(in.probability[i] > 0)) continue;
    for (size_t r = 0; r < in.robots.size(); ++r) {
      if (Reaches(in, r, i)) {
        out.push_back(i);
        break;
      }
    }
  }
  return out;
}

// One robot's instance with the probability of every location outside `share` set to 0.
TimeInstance Masked(const TimeInstance& single, const std::vector<size_t>& share) {
  TimeInstance masked = single;
  std::fill(masked.probability.begin(), masked.probability.end(), 0.0);
  for (size_t i : share) masked.probability[i] = single.probability[i];
  return masked;
}

// Robot r's best order of every subset of `loc` (bit a = loc[a]), and its objective (+inf
// for a subset it cannot reach all of).
struct SubsetBest {
  std::vector<double> cost;
  std::vector<std::vector<size_t>> order;
};

SubsetBest BestPerSubset(const TeamInstance& in, size_t r, const std::vector<size_t>& loc) {
  const size_t full = (size_t{1} << loc.size()) - 1;
  SubsetBest out{std::vector<double>(full + 1, kInf), std::vector<std::vector<size_t>>(full + 1)};
  out.cost[0] = 0;
  const TimeInstance single = in.ForRobot(r);
  std::vector<size_t> share;
  for (size_t mask = 1; mask <= full; ++mask) {
    share.clear();
    bool reachable = true;
    for (size_t a = 0; a < loc.size(); ++a) {
      if (!(mask & (size_t{1} << a))) continue;
      share.push_back(loc[a]);
      reachable = reachable && Reaches(in, r, loc[a]);
    }
    if (!reachable) continue;
    auto best = ExactExpectedTimeOrder(Masked(single, share), static_cast<int>(loc.size()));
    if (!best.ok() || best->order.size() != share.size()) continue;
    out.cost[mask] = best->objective;
    out.order[mask] = std::move(best->order);
  }
  return out;
}

}  // namespace

TimeInstance TeamInstance::ForRobot(size_t r) const {
  return TimeInstance{probability, robots[r].search_s, robots[r].travel_s};
}

double TeamObjective(const TeamInstance& in, const std::vector<std::vector<size_t>>& orders) {
  double total = 0;
  for (size_t r = 0; r < orders.size(); ++r) {
    total += ExpectedTimeObjective(in.ForRobot(r), orders[r]);
  }
  return total;
}

// The best split: g_r(M), the least objective of robots 0..r searching exactly M, is
// min over S within M of g_{r-1}(M - S) + best_r(S).
Result<TeamPlan> ExactTeamPlan(const TeamInstance& in, int max_n) {
  if (in.robots.empty()) return Status::InvalidArgument("a team plan needs at least one robot");
  const std::vector<size_t> loc = Plannable(in);
  if (static_cast<int>(loc.size()) > max_n) {
    return Status::InvalidArgument("the exact team planner takes at most " + std::to_string(max_n) +
                                   " locations; this plan has " + std::to_string(loc.size()));
  }
  const size_t full = (size_t{1} << loc.size()) - 1;
  std::vector<SubsetBest> best;
  for (size_t r = 0; r < in.robots.size(); ++r) best.push_back(BestPerSubset(in, r, loc));
  std::vector<double> g = best[0].cost;
  std::vector<std::vector<size_t>> pick(in.robots.size(), std::vector<size_t>(full + 1, 0));
  for (size_t r = 1; r < in.robots.size(); ++r) {
    std::vector<double> next(full + 1, kInf);
    for (size_t mask = 0; mask <= full; ++mask) {
      for (size_t sub = mask;; sub = (sub - 1) & mask) {
        const double value = g[mask ^ sub] + best[r].cost[sub];
        if (value < next[mask]) {
          next[mask] = value;
          pick[r][mask] = sub;
        }
        if (sub == 0) break;
      }
    }
    g = std::move(next);
  }
  TeamPlan plan;
  plan.orders.resize(in.robots.size());
  size_t mask = full;
  for (size_t r = in.robots.size(); r-- > 1;) {
    plan.orders[r] = best[r].order[pick[r][mask]];
    mask ^= pick[r][mask];
  }
  plan.orders[0] = best[0].order[mask];
  plan.objective = TeamObjective(in, plan.orders);
  plan.optimal = true;
  return plan;
}

namespace {

// The heuristic's state: each robot's share in order, and its objective.
class TeamSearch {
 public:
  TeamSearch(const TeamInstance& in, const HeuristicOptions& options)
      : in_(in), options_(options), orders_(in.robots.size()), cost_(in.robots.size(), 0) {
    for (size_t r = 0; r < in.robots.size(); ++r) singles_.push_back(in.ForRobot(r));
    deadline_ = Now() + options.budget_s;
  }

  // The most probable location inserted first, then restarts from shuffled insertion orders
  // (a fixed seed: the same instance gets the same plan) while the budget lasts.
  TeamPlan Run() {
    std::vector<size_t> loc = Plannable(in_);
    std::stable_sort(loc.begin(), loc.end(),
                     [&](size_t a, size_t b) { return in_.probability[a] > in_.probability[b]; });
    TeamPlan best = Descend(loc);
    std::mt19937_64 rng(kRestartSeed);
    for (int restart = 0; restart < kRestarts && Now() < deadline_; ++restart) {
      std::shuffle(loc.begin(), loc.end(), rng);
      TeamPlan plan = Descend(loc);
      if (plan.objective < best.objective - kEps) best = std::move(plan);
    }
    return best;
  }

 private:
  double Now() const { return options_.clock ? options_.clock->NowS() : SteadyClock().NowS(); }
  double Cost(size_t r, const std::vector<size_t>& order) const {
    return ExpectedTimeObjective(singles_[r], order);
  }

  // Where location i adds the least: robot and position, and that increase.
  struct Spot {
    size_t robot = 0, at = 0;
    double delta = kInf;
  };
  Spot BestSpot(size_t i, size_t skip_robot = SIZE_MAX) const {
    Spot best;
    for (size_t r = 0; r < orders_.size(); ++r) {
      if (r == skip_robot || !Reaches(in_, r, i)) continue;
      std::vector<size_t> trial = orders_[r];
      trial.insert(trial.begin(), i);
      for (size_t at = 0;; ++at) {
        const double delta = Cost(r, trial) - cost_[r];
        if (delta < best.delta) best = {r, at, delta};
        if (at + 1 == trial.size()) break;
        std::swap(trial[at], trial[at + 1]);
      }
    }
    return best;
  }

  // Insertion in the order given from empty shares, then local search to a local optimum.
  TeamPlan Descend(const std::vector<size_t>& insertion) {
    for (size_t r = 0; r < orders_.size(); ++r) {
      orders_[r].clear();
      cost_[r] = 0;
    }
    for (size_t i : insertion) InsertBest(i);
    for (int pass = 0; pass < options_.max_passes && Now() < deadline_; ++pass) {
      bool improved = Reorder();
      improved = Relocate() || improved;
      improved = Swap() || improved;
      if (!improved) break;
    }
    return TeamPlan{orders_, TeamObjective(in_, orders_), false};
  }

  void InsertBest(size_t i) {
    const Spot spot = BestSpot(i);
    if (!std::isfinite(spot.delta)) return;
    orders_[spot.robot].insert(orders_[spot.robot].begin() + static_cast<long>(spot.at), i);
    cost_[spot.robot] += spot.delta;
  }

  bool Reorder();
  bool Relocate();
  bool Swap();

  const TeamInstance& in_;
  HeuristicOptions options_;
  std::vector<TimeInstance> singles_;
  std::vector<std::vector<size_t>> orders_;
  std::vector<double> cost_;
  double deadline_ = 0;
};

// Each share in its best order: exactly when small, by the single-robot heuristic otherwise.
bool TeamSearch::Reorder() {
  bool improved = false;
  for (size_t r = 0; r < orders_.size(); ++r) {
    if (orders_[r].size() < 2) continue;
    const TimeInstance masked = Masked(singles_[r], orders_[r]);
    TimedOrder better;
    if (orders_[r].size() <= kExactShare) {
      better = ExactExpectedTimeOrder(masked, kExactShare).value();
    } else {
      HeuristicOptions o = options_;
      o.budget_s = std::max(0.0, std::min(o.budget_s, deadline_ - Now()) / 4);
      better = HeuristicExpectedTimeOrder(masked, o);
    }
    if (better.order.size() == orders_[r].size() && better.objective < cost_[r] - kEps) {
      orders_[r] = std::move(better.order);
      cost_[r] = better.objective;
      improved = true;
    }
  }
  return improved;
}

// A location moved to where it adds least elsewhere, when that beats keeping it.
bool TeamSearch::Relocate() {
  bool improved = false;
  for (size_t from = 0; from < orders_.size(); ++from) {
    for (size_t k = 0; k < orders_[from].size() && Now() < deadline_;) {
      const size_t i = orders_[from][k];
      std::vector<size_t> without = orders_[from];
      without.erase(without.begin() + static_cast<long>(k));
      const double saved = cost_[from] - Cost(from, without);
      const Spot spot = BestSpot(i, from);
      if (spot.delta < saved - kEps) {
        orders_[from] = std::move(without);
        cost_[from] -= saved;
        orders_[spot.robot].insert(orders_[spot.robot].begin() + static_cast<long>(spot.at), i);
        cost_[spot.robot] += spot.delta;
        improved = true;
        continue;  // the next location is now at k
      }
      ++k;
    }
  }
  return improved;
}

// Two locations of two robots exchanged, each in the other's place, when that is better.
bool TeamSearch::Swap() {
  bool improved = false;
  for (size_t a = 0; a < orders_.size(); ++a) {
    for (size_t b = a + 1; b < orders_.size(); ++b) {
      for (size_t x = 0; x < orders_[a].size() && Now() < deadline_; ++x) {
        for (size_t y = 0; y < orders_[b].size(); ++y) {
          const size_t i = orders_[a][x], j = orders_[b][y];
          if (!Reaches(in_, a, j) || !Reaches(in_, b, i)) continue;
          std::vector<size_t> na = orders_[a], nb = orders_[b];
          na[x] = j;
          nb[y] = i;
          const double ca = Cost(a, na), cb = Cost(b, nb);
          if (ca + cb < cost_[a] + cost_[b] - kEps) {
            orders_[a] = std::move(na);
            orders_[b] = std::move(nb);
            cost_[a] = ca;
            cost_[b] = cb;
            improved = true;
          }
        }
      }
    }
  }
  return improved;
}

}  // namespace

TeamPlan HeuristicTeamPlan(const TeamInstance& in, const HeuristicOptions& options) {
  if (in.robots.empty()) return {};
  return TeamSearch(in, options).Run();
}

RobotTimes RobotTimesFrom(const std::vector<ExpectedTimeInput>& inputs,
                          const Eigen::Vector2d& start, double speed_mps,
                          DistanceOracle& distance) {
  const auto built = BuildTimeInstance(inputs, start, speed_mps, distance);
  const size_t n = inputs.size(), m = built.planned.size();
  RobotTimes times;
  times.travel_s.assign((n + 1) * (n + 1), std::numeric_limits<double>::infinity());
  for (const auto& in : inputs) times.search_s.push_back(in.search_s);
  const auto index = [&](size_t a) { return a == 0 ? 0 : built.planned[a - 1] + 1; };
  for (size_t a = 0; a <= m; ++a) {
    for (size_t b = 0; b <= m; ++b)
      times.travel_s[index(a) * (n + 1) + index(b)] = built.instance.travel(a, b);
  }
  return times;
}

}  // namespace seekd::planner
