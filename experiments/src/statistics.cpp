#include "seekd/experiments/statistics.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
#include <utility>

namespace seekd::experiments {
namespace {

// Average ranks (1-based) of `values`, and the sum over tie groups of t^3 - t.
std::pair<std::vector<double>, double> Ranks(const std::vector<double>& values) {
  std::vector<size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  double ties = 0;
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    const double rank = (i + j) / 2.0 + 1.0;
    for (size_t k = i; k <= j; ++k) ranks[order[k]] = rank;
    const double t = static_cast<double>(j - i + 1);
    ties += t * t * t - t;
    i = j + 1;
  }
  return {ranks, ties};
}

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Two-sided p from a statistic with mean mu and sd sigma, with the continuity correction.
double NormalTwoSided(double statistic, double mu, double sigma) {
  if (sigma <= 0) return 1.0;
  const double d = std::abs(statistic - mu);
  const double z = std::max(0.0, d - 0.5) / sigma;
  return std::min(1.0, 2.0 * (1.0 - NormalCdf(z)));
}

}  // namespace

double Quantile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double h = (values.size() - 1) * std::clamp(p, 0.0, 1.0);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - lo) * (values[hi] - values[lo]);
}

Summary Summarise(std::vector<double> values) {
  Summary s;
  s.n = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.median = Quantile(values, 0.5);
  s.q1 = Quantile(values, 0.25);
  s.q3 = Quantile(values, 0.75);
  s.min = values.front();
  s.max = values.back();
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  return s;
}

RankTest MannWhitneyU(const std::vector<double>& x, const std::vector<double>& y) {
  RankTest r;
  const size_t n1 = x.size(), n2 = y.size();
  r.n = n1 + n2;
  if (n1 == 0 || n2 == 0) return r;
  std::vector<double> all(x);
  all.insert(all.end(), y.begin(), y.end());
  const auto [ranks, ties] = Ranks(all);
  const double r1 = std::accumulate(ranks.begin(), ranks.begin() + static_cast<long>(n1), 0.0);
  const double u1 = r1 - n1 * (n1 + 1) / 2.0;
  r.statistic = u1;
  r.effect_size = 2.0 * u1 / (static_cast<double>(n1) * n2) - 1.0;
  const double mu = n1 * n2 / 2.0;
  if (ties == 0 && n1 <= 25 && n2 <= 25) {
    // Counts of arrangements with U = u: f(i, j, u) = f(i - 1, j, u - j) + f(i, j - 1, u).
    const size_t max_u = n1 * n2;
    std::vector<std::vector<double>> prev(n2 + 1), cur(n2 + 1);
    for (size_t j = 0; j <= n2; ++j) prev[j].assign(max_u + 1, 0), prev[j][0] = 1;  // i = 0
    for (size_t i = 1; i <= n1; ++i) {
      for (size_t j = 0; j <= n2; ++j) {
        cur[j].assign(max_u + 1, 0);
        for (size_t u = 0; u <= i * j; ++u) {
          double v = (u >= j ? prev[j][u - j] : 0);
          if (j > 0) v += cur[j - 1][u];
          cur[j][u] = v;
        }
      }
      std::swap(prev, cur);
    }
    const std::vector<double>& counts = prev[n2];
    const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
    const double u_small = std::min(u1, n1 * n2 - u1);
    double tail = 0;
    for (size_t u = 0; u <= static_cast<size_t>(std::floor(u_small + 1e-9)); ++u) tail += counts[u];
    r.p_value = std::min(1.0, 2.0 * tail / total);
    r.exact = true;
    return r;
  }
  const double n = static_cast<double>(n1 + n2);
  const double variance = n1 * n2 / 12.0 * ((n + 1) - ties / (n * (n - 1)));
  r.p_value = NormalTwoSided(u1, mu, std::sqrt(variance));
  return r;
}

RankTest WilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y) {
  assert(x.size() == y.size());
  RankTest r;
  std::vector<double> d;
  for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (x[i] != y[i]) d.push_back(x[i] - y[i]);
  }
  const size_t n = d.size();
  r.n = n;
  if (n == 0) return r;
  std::vector<double> magnitude(n);
  for (size_t i = 0; i < n; ++i) magnitude[i] = std::abs(d[i]);
  const auto [ranks, ties] = Ranks(magnitude);
  double w_plus = 0;
  for (size_t i = 0; i < n; ++i) {
    if (d[i] > 0) w_plus += ranks[i];
  }
  const double total_rank = n * (n + 1) / 2.0;
  r.statistic = w_plus;
  r.effect_size = (2 * w_plus - total_rank) / total_rank;
  if (ties == 0 && n <= 30) {
    // Counts of subsets of {1..n} by their sum.
    const size_t max_w = static_cast<size_t>(total_rank);
    std::vector<double> counts(max_w + 1, 0);
    counts[0] = 1;
    for (size_t k = 1; k <= n; ++k) {
      for (size_t w = max_w; w >= k; --w) counts[w] += counts[w - k];
    }
    const double w_small = std::min(w_plus, total_rank - w_plus);
    double tail = 0;
    for (size_t w = 0; w <= static_cast<size_t>(std::floor(w_small + 1e-9)); ++w) tail += counts[w];
    r.p_value = std::min(1.0, 2.0 * tail / std::pow(2.0, static_cast<double>(n)));
    r.exact = true;
    return r;
  }
  const double variance = n * (n + 1) * (2.0 * n + 1) / 24.0 - ties / 48.0;
  r.p_value = NormalTwoSided(w_plus, total_rank / 2.0, std::sqrt(variance));
  return r;
}

}  // namespace seekd::experiments
