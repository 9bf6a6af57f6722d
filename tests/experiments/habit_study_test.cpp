// The habit study on a few homes: reproducible, the first search is the same for the
// annotated and learned planners (nothing is learned yet), learning pays once there is
// evidence, and options out of range are refused.
#include "seekd/experiments/habit_study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace seekd::experiments {
namespace {

HabitStudyOptions Small() {
  HabitStudyOptions o;
  o.homes = 12;
  o.searches = 30;
  o.change_at = 0;
  o.seed = 3;
  return o;
}

double MeanOf(const std::vector<double>& v, std::size_t from, std::size_t to) {
  return std::accumulate(v.begin() + from, v.begin() + to, 0.0) / (to - from);
}

TEST(HabitStudyTest, LearningPaysOnceThereIsEvidenceAndTheStudyIsReproducible) {
  auto a = RunHabitStudy(Small());
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->homes, 12);
  ASSERT_GT(a->objects, 12) << "homes have one to three targets";
  for (int m = 0; m < kMethods; ++m) {
    ASSERT_EQ(a->seconds[m].size(), static_cast<std::size_t>(a->objects));
    for (const auto& s : a->seconds[m]) {
      ASSERT_EQ(s.size(), 30u);
      for (double v : s) EXPECT_TRUE(std::isfinite(v) && v > 0) << HabitMethodName(m);
    }
  }
  for (int o = 0; o < a->objects; ++o)
    EXPECT_DOUBLE_EQ(a->seconds[kLearned][o][0], a->seconds[kAnnotated][o][0]) << "object " << o;
  const auto annotated = a->Mean(kAnnotated), learned = a->Mean(kLearned);
  const auto oracle = a->Mean(kOracle);
  EXPECT_LT(MeanOf(learned, 15, 30), 0.9 * MeanOf(annotated, 15, 30));
  EXPECT_LT(MeanOf(oracle, 0, 30), MeanOf(annotated, 0, 30));
  auto b = RunHabitStudy(Small());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(HabitStudyCsv(*a), HabitStudyCsv(*b));
  const std::string report = HabitStudyReport(*a, Small(), "");
  EXPECT_NE(report.find("After 20 searches"), std::string::npos) << report;
}

TEST(HabitStudyTest, OptionsOutOfRangeAreRefused) {
  auto o = Small();
  o.change_at = 31;
  EXPECT_EQ(RunHabitStudy(o).status().code(), StatusCode::kInvalidArgument);
  o = Small();
  o.learning.half_life_s = 0;
  EXPECT_EQ(RunHabitStudy(o).status().code(), StatusCode::kInvalidArgument);
  o = Small();
  o.new_place = 1;
  EXPECT_EQ(RunHabitStudy(o).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace seekd::experiments
