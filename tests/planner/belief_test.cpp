// The belief: categories become probabilities, and the Bayes updates after a look, checked
// against posteriors computed by hand.
#include "seekd/planner/belief.hpp"

#include <gtest/gtest.h>

#include <numeric>

namespace seekd::planner {
namespace {

TEST(BeliefTest, CategoriesBecomeProbabilitiesNormalisedPerObject) {
  const std::vector<PriorCategory> c = {PriorCategory::kGuaranteed, PriorCategory::kLikely,
                                        PriorCategory::kUnlikely, PriorCategory::kImpossible};
  const auto p = LocationProbabilities(c, {});
  // Weights 1.0, 0.6, 0.2, 0 over 1.8.
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NEAR(p[0], 1.0 / 1.8, 1e-12);
  EXPECT_NEAR(p[1], 0.6 / 1.8, 1e-12);
  EXPECT_NEAR(p[2], 0.2 / 1.8, 1e-12);
  EXPECT_EQ(p[3], 0);
  ProbabilityTable table;
  table.elsewhere = 0.1;
  const auto q = LocationProbabilities(c, table);
  EXPECT_NEAR(std::accumulate(q.begin(), q.end(), 0.0), 0.9, 1e-12);
  const std::vector<PriorCategory> none = {PriorCategory::kImpossible};
  EXPECT_EQ(LocationProbabilities(none, {}), std::vector<double>{0.0});
  table.likely = 2;
  EXPECT_FALSE(table.Validate().ok());
  EXPECT_FALSE((DetectorModel{0.5, 0.6}).Validate().ok());
}

TEST(BeliefTest, AMissLowersThatLocationAndRaisesTheOthers) {
  // P = (0.5, 0.3, 0.2), detection 0.9, false alarm 0.05. A miss at 0 multiplies by
  // (0.1, 0.95, 0.95): (0.05, 0.285, 0.19) / 0.525.
  Belief b({0.5, 0.3, 0.2});
  b.Miss(0, {0.9, 0.05});
  EXPECT_NEAR(b.p()[0], 0.05 / 0.525, 1e-12);   // 0.0952
  EXPECT_NEAR(b.p()[1], 0.285 / 0.525, 1e-12);  // 0.5429
  EXPECT_NEAR(b.p()[2], 0.19 / 0.525, 1e-12);   // 0.3619
  EXPECT_NEAR(b.elsewhere(), 0, 1e-12);
}

TEST(BeliefTest, ADetectionRaisesThatLocation) {
  // P = (0.5, 0.3, 0.2); a report at 1 multiplies by (0.05, 0.9, 0.05): (0.025, 0.27, 0.01)
  // / 0.305.
  Belief b({0.5, 0.3, 0.2});
  b.Detection(1, {0.9, 0.05});
  EXPECT_NEAR(b.p()[0], 0.025 / 0.305, 1e-12);  // 0.0820
  EXPECT_NEAR(b.p()[1], 0.27 / 0.305, 1e-12);   // 0.8852
  EXPECT_NEAR(b.p()[2], 0.01 / 0.305, 1e-12);   // 0.0328
}

TEST(BeliefTest, ElsewhereTakesPartInTheUpdate) {
  // P = (0.4, 0.4), elsewhere 0.2; a miss at 0: (0.04, 0.38, 0.19) / 0.61.
  Belief b({0.4, 0.4});
  b.Miss(0, {0.9, 0.05});
  EXPECT_NEAR(b.p()[0], 0.04 / 0.61, 1e-12);
  EXPECT_NEAR(b.p()[1], 0.38 / 0.61, 1e-12);
  EXPECT_NEAR(b.elsewhere(), 0.19 / 0.61, 1e-12);
}

// A search's table: per target, a miss, a weak detection or a find at one location.
TEST(BeliefTest, ALookUpdatesEveryTargetsColumnByItsOutcome) {
  BeliefTable belief = {
      {"loc-1", {0.5, 0.5, 0.5}}, {"loc-2", {0.3, 0.3, 0.3}}, {"loc-3", {0.2, 0.2, 0.2}}};
  const std::vector<LookOutcome> outcomes = {LookOutcome::kMiss, LookOutcome::kWeakDetection,
                                             LookOutcome::kFound};
  UpdateAfterLook(belief, "loc-2", outcomes, {0.9, 0.05});
  // Target 0, a miss at loc-2 (index 1): (0.5, 0.3, 0.2) * (0.95, 0.1, 0.95) / 0.695.
  EXPECT_NEAR(belief["loc-1"][0], 0.475 / 0.695, 1e-12);
  EXPECT_NEAR(belief["loc-2"][0], 0.03 / 0.695, 1e-12);
  EXPECT_NEAR(belief["loc-3"][0], 0.19 / 0.695, 1e-12);
  // Target 1, a weak detection there: (0.5, 0.3, 0.2) * (0.05, 0.9, 0.05) / 0.305.
  EXPECT_NEAR(belief["loc-2"][1], 0.27 / 0.305, 1e-12);
  EXPECT_NEAR(belief["loc-1"][1], 0.025 / 0.305, 1e-12);
  // Target 2 was found: nothing is left to find anywhere.
  for (const auto& [id, p] : belief) EXPECT_EQ(p[2], 0.0) << id;

  // A location outside the table changes no miss or detection.
  BeliefTable before = belief;
  const std::vector<LookOutcome> misses(3, LookOutcome::kMiss);
  UpdateAfterLook(belief, "loc-9", misses, {0.9, 0.05});
  EXPECT_EQ(belief, before);
}

}  // namespace
}  // namespace seekd::planner
