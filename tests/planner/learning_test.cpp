// The learned priors: the annotated prior alone, found objects, searches in vain, forgetting,
// the last sighting's share and the options' ranges.
#include "seekd/planner/learning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace seekd::planner {
namespace {

constexpr double kDay = 86400.0;
const std::vector<double> kAnnotated = {0.5, 0.3, 0.2};  // three locations, nothing elsewhere

LearningOptions NoRecency() {
  LearningOptions o;
  o.recency = 0;
  return o;
}

SearchEvidence FoundAt(std::size_t i, double day) { return {day * kDay, i, {i}}; }

double Sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

TEST(LearningTest, WithoutEvidenceTheAnnotatedPriorIsTheAnswer) {
  const auto learned = Learn(kAnnotated, {}, {}, {}, 10 * kDay);
  ASSERT_EQ(learned.probabilities.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(learned.probabilities[i], kAnnotated[i], 1e-12);
  EXPECT_EQ(learned.evidence_weight, 0);
}

TEST(LearningTest, WhereTheObjectIsFoundGainsAndTheMassIsKept) {
  std::vector<SearchEvidence> past;
  for (int d = 0; d < 20; ++d) past.push_back(FoundAt(2, d));
  const auto learned = Learn(kAnnotated, past, {}, NoRecency(), 20 * kDay);
  // (0.2 * 2 + sum of 2^(-k/7), k = 1..20) / (2 + that sum) = 0.844
  EXPECT_NEAR(learned.probabilities[2], 0.844, 0.001);  // from 0.2
  EXPECT_LT(learned.probabilities[0], kAnnotated[0]);
  EXPECT_NEAR(Sum(learned.probabilities), 1.0, 1e-12);
  // An annotation with "elsewhere" keeps its share of it.
  const auto partial = Learn({0.4, 0.2, 0.1}, past, {}, NoRecency(), 20 * kDay);
  EXPECT_NEAR(Sum(partial.probabilities), 0.7, 1e-12);
}

TEST(LearningTest, ASearchInVainLowersTheSearchedPlacesAsBayesWould) {
  DetectorModel detector;
  const SearchEvidence missed{1 * kDay, std::nullopt, {0}};
  const auto learned = Learn(kAnnotated, {missed}, detector, NoRecency(), 1 * kDay);
  EXPECT_LT(learned.probabilities[0], kAnnotated[0]);
  EXPECT_GT(learned.probabilities[1], kAnnotated[1]);
  EXPECT_GT(learned.probabilities[2], kAnnotated[2]);
  // The direction and order of the Bayes update of one look, softened by the prior's strength.
  Belief bayes(kAnnotated);
  bayes.Miss(0, {detector.detection, 0});
  EXPECT_GT(learned.probabilities[0], bayes.p()[0]);
  EXPECT_NEAR(learned.probabilities[1] / learned.probabilities[2], bayes.p()[1] / bayes.p()[2],
              1e-9);
}

TEST(LearningTest, OldEvidenceFadesWithItsHalfLife) {
  std::vector<SearchEvidence> past;
  for (int d = 0; d < 20; ++d) past.push_back(FoundAt(2, d));
  LearningOptions o = NoRecency();
  o.half_life_s = 1 * kDay;
  const auto fresh = Learn(kAnnotated, past, {}, o, 19 * kDay);
  const auto stale = Learn(kAnnotated, past, {}, o, 59 * kDay);  // 40 half-lives later
  EXPECT_NEAR(fresh.probabilities[2], (0.4 + 2.0) / 4.0, 0.001);
  EXPECT_NEAR(stale.probabilities[2], kAnnotated[2], 1e-6);
  EXPECT_NEAR(fresh.evidence_weight, 2.0, 0.01);  // 1 + 1/2 + 1/4 + ...
}

TEST(LearningTest, AMovedObjectIsLearnedAgainWithTheLastSightingsHelp) {
  std::vector<SearchEvidence> past;
  for (int d = 0; d < 25; ++d) past.push_back(FoundAt(0, d));
  for (int d = 25; d < 30; ++d) past.push_back(FoundAt(1, d));
  const auto learned = Learn(kAnnotated, past, {}, {}, 29 * kDay);
  EXPECT_GT(learned.probabilities[1], learned.probabilities[0]);
  const auto without = Learn(kAnnotated, past, {}, NoRecency(), 29 * kDay);
  EXPECT_LT(without.probabilities[1], learned.probabilities[1]);
}

TEST(LearningTest, TheLastSightingsShareHalvesWithItsHalfLife) {
  LearningOptions o;
  o.recency = 0.5;
  o.recency_half_life_s = 1 * kDay;
  o.prior_strength = 1e6;  // the counts barely move: the share is what changes
  const std::vector<SearchEvidence> past = {FoundAt(2, 0)};
  const auto now = Learn(kAnnotated, past, {}, o, 0);
  const auto later = Learn(kAnnotated, past, {}, o, 1 * kDay);
  EXPECT_NEAR(now.probabilities[2], 0.5 * 0.2 + 0.5, 1e-5);
  EXPECT_NEAR(later.probabilities[2], 0.75 * 0.2 + 0.25, 1e-5);
}

TEST(LearningTest, OptionsOutOfRangeAreRefused) {
  EXPECT_TRUE(LearningOptions{}.Validate().ok());
  for (auto bad : {LearningOptions{0}, LearningOptions{kDay, 0}, LearningOptions{kDay, 2, 1},
                   LearningOptions{kDay, 2, -0.1}, LearningOptions{kDay, 2, 0.5, -1},
                   LearningOptions{std::nan(""), 2, 0.5, kDay}}) {
    EXPECT_EQ(bad.Validate().code(), StatusCode::kInvalidArgument);
  }
}

}  // namespace
}  // namespace seekd::planner
