#include "seekd/experiments/statistics.hpp"

#include <gtest/gtest.h>

#include <random>

namespace seekd::experiments {
namespace {

TEST(StatisticsSummaryTest, QuartilesByLinearInterpolation) {
  // R: quantile(c(1, 2, 3, 4, 5, 6, 7, 8)) -> 25% 2.75, 50% 4.5, 75% 6.25.
  const Summary s = Summarise({8, 1, 7, 2, 6, 3, 5, 4});
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.q1, 2.75);
  EXPECT_DOUBLE_EQ(s.median, 4.5);
  EXPECT_DOUBLE_EQ(s.q3, 6.25);
  EXPECT_DOUBLE_EQ(s.iqr(), 3.5);
  EXPECT_DOUBLE_EQ(s.mean, 4.5);
  EXPECT_DOUBLE_EQ(Quantile({5}, 0.9), 5.0);
  EXPECT_EQ(Summarise({}).n, 0u);
}

TEST(StatisticsMannWhitneyTest, CompletelySeparatedSamples) {
  // x = {1, 2, 3} below y = {4, 5, 6}: U = 0; of C(6, 3) = 20 equally likely arrangements one
  // gives U = 0 and one U = 9, so the two-sided p = 2 / 20 = 0.1.
  const RankTest t = MannWhitneyU({1, 2, 3}, {4, 5, 6});
  EXPECT_TRUE(t.exact);
  EXPECT_DOUBLE_EQ(t.statistic, 0);
  EXPECT_NEAR(t.p_value, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(t.effect_size, -1.0);
  // Four against four: 2 / C(8, 4) = 2 / 70.
  EXPECT_NEAR(MannWhitneyU({5, 6, 7, 8}, {1, 2, 3, 4}).p_value, 2.0 / 70.0, 1e-12);
}

TEST(StatisticsMannWhitneyTest, MatchesRsDocumentedExample) {
  // R's ?wilcox.test example: W = 35, one-sided ("greater") p = 0.1272, so two-sided 0.2544.
  const std::vector<double> x = {0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46};
  const std::vector<double> y = {1.15, 0.88, 0.90, 0.74, 1.21};
  const RankTest t = MannWhitneyU(x, y);
  EXPECT_DOUBLE_EQ(t.statistic, 35);
  EXPECT_TRUE(t.exact);
  EXPECT_NEAR(t.p_value, 0.2544, 5e-4);
  EXPECT_NEAR(t.effect_size, 2.0 * 35 / 50 - 1, 1e-12);
}

TEST(StatisticsMannWhitneyTest, NormalApproximationAgreesWithExactForModerateSamples) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> a(0, 1), b(0.8, 1);
  std::vector<double> x, y;
  for (int i = 0; i < 20; ++i) x.push_back(a(rng)), y.push_back(b(rng));
  const RankTest exact = MannWhitneyU(x, y);
  ASSERT_TRUE(exact.exact);
  // One tie forces the approximation; the tie barely changes the ranks.
  y[0] = x[0];
  const RankTest approx = MannWhitneyU(x, y);
  EXPECT_FALSE(approx.exact);
  EXPECT_NEAR(approx.p_value, exact.p_value, 0.02);
  EXPECT_LT(exact.p_value, 0.05);
}

TEST(StatisticsMannWhitneyTest, TiedSamplesUseTheTieCorrection) {
  // All values equal: no evidence of a difference at all.
  EXPECT_DOUBLE_EQ(MannWhitneyU({2, 2, 2}, {2, 2, 2}).p_value, 1.0);
}

TEST(StatisticsWilcoxonTest, MatchesRsDocumentedPairedExample) {
  // R's ?wilcox.test depression example: V = 40, one-sided p = 0.01953 = 10 / 512 (ten subsets
  // of {1..9} sum to 5 or less), so the two-sided p is 20 / 512 = 0.0390625.
  const std::vector<double> x = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  const RankTest t = WilcoxonSignedRank(x, y);
  EXPECT_TRUE(t.exact);
  EXPECT_DOUBLE_EQ(t.statistic, 40);
  EXPECT_NEAR(t.p_value, 20.0 / 512.0, 1e-12);
  EXPECT_NEAR(t.effect_size, (40.0 - 5.0) / 45.0, 1e-12);
  EXPECT_EQ(t.n, 9u);
}

TEST(StatisticsWilcoxonTest, ZeroDifferencesAreDroppedAndIdenticalPairsGiveOne) {
  const RankTest same = WilcoxonSignedRank({1, 2, 3}, {1, 2, 3});
  EXPECT_EQ(same.n, 0u);
  EXPECT_DOUBLE_EQ(same.p_value, 1.0);
  // The zero difference is dropped, leaving d = {3, -1}: |d| ranks {2, 1}, W+ = 2. Of the four
  // sign patterns, W+ takes 0, 1, 2, 3; P(W+ <= 1) = 2/4, so the two-sided p is 1.
  const RankTest t = WilcoxonSignedRank({1, 5, 3}, {1, 2, 4});
  EXPECT_EQ(t.n, 2u);
  EXPECT_DOUBLE_EQ(t.statistic, 2);
  EXPECT_DOUBLE_EQ(t.p_value, 1.0);
}

}  // namespace
}  // namespace seekd::experiments
