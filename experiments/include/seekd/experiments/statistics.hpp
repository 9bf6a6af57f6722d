#pragma once
// Descriptive statistics and the two-sided rank tests the experiments report: the
// Mann-Whitney U test for independent samples and the Wilcoxon signed-rank test for paired ones.
// Exact p-values for small samples without ties, the normal approximation with tie and
// continuity corrections otherwise.

#include <cstddef>
#include <vector>

namespace seekd::experiments {

struct Summary {
  size_t n = 0;
  double median = 0;
  double q1 = 0;  // 25th percentile (linear interpolation, R's type 7)
  double q3 = 0;  // 75th percentile
  double iqr() const { return q3 - q1; }
  double min = 0;
  double max = 0;
  double mean = 0;
};

// Empty input gives n = 0 and zeros.
Summary Summarise(std::vector<double> values);

// The p-th quantile (0 <= p <= 1) by linear interpolation between order statistics (R type 7).
double Quantile(std::vector<double> values, double p);

struct RankTest {
  double statistic = 0;  // U of the first sample (Mann-Whitney) or W+ (Wilcoxon)
  double p_value = 1;    // two-sided
  bool exact = false;    // exact distribution, or normal approximation
  // Mann-Whitney: rank-biserial correlation 2 U / (n1 n2) - 1, in [-1, 1], positive when the
  // first sample tends to be larger. Wilcoxon: matched-pairs rank-biserial (W+ - W-) / (W+ + W-).
  double effect_size = 0;
  size_t n = 0;  // pairs used (Wilcoxon: non-zero differences); n1 + n2 (Mann-Whitney)
};

// Two-sided Mann-Whitney U test of x against y. Exact when both samples have at most 25 values
// and there are no ties; otherwise the normal approximation.
RankTest MannWhitneyU(const std::vector<double>& x, const std::vector<double>& y);

// Two-sided Wilcoxon signed-rank test of the paired differences x[i] - y[i] (zeros dropped).
// Exact for at most 30 non-zero differences without ties; otherwise the normal approximation.
// x and y must have the same length.
RankTest WilcoxonSignedRank(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace seekd::experiments
