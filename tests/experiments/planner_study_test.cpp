// The planner study on a few homes: the optimum bounds every order, and it is reproducible.
#include "seekd/experiments/planner_study.hpp"

#include <gtest/gtest.h>

namespace seekd::experiments {
namespace {

TEST(PlannerStudyTest, TheOptimumIsNeverBeatenAndTheStudyIsReproducible) {
  PlannerStudyOptions options;
  options.homes = 6;
  options.seed = 4;
  auto a = RunPlannerStudy(options);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_EQ(a->rows.size(), 6u);
  for (const auto& r : a->rows) {
    EXPECT_GE(r.locations, 5);
    EXPECT_LE(r.locations, 14);
    EXPECT_GT(r.optimum, 0);
    for (double v : {r.normal_euclidean, r.normal, r.weighted, r.quadratic, r.heuristic})
      EXPECT_GE(v, r.optimum * (1 - 1e-12)) << r.home;
  }
  auto b = RunPlannerStudy(options);
  ASSERT_TRUE(b.ok());
  for (size_t i = 0; i < a->rows.size(); ++i) {
    EXPECT_EQ(a->rows[i].home, b->rows[i].home);
    EXPECT_DOUBLE_EQ(a->rows[i].optimum, b->rows[i].optimum);
    EXPECT_DOUBLE_EQ(a->rows[i].normal, b->rows[i].normal);
  }
  const std::string report = PlannerStudyReport(*a, options);
  EXPECT_NE(report.find("| expected_time, exact | 1.0000 |"), std::string::npos) << report;
  const std::string csv = PlannerStudyCsv(*a);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
}

TEST(PlannerStudyTest, RefusesARangeTheExactPlannerCannotTake) {
  PlannerStudyOptions options;
  options.max_locations = 30;
  EXPECT_EQ(RunPlannerStudy(options).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace seekd::experiments
