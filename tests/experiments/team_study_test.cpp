#include "seekd/experiments/team_study.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace seekd::experiments {
namespace {

TEST(TeamStudyTest, AnotherRobotNeverLengthensAnExactPlanAndTheReportSaysSo) {
  TeamStudyOptions options;
  options.homes = 4;
  options.layouts = {"small"};  // 5-9 locations: planned exactly
  auto rows = RunTeamStudy(options);
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  ASSERT_EQ(rows->size(), 4u);
  for (const auto& r : *rows) {
    EXPECT_GT(r.locations, 0) << r.home;
    EXPECT_TRUE(r.exact[1] && r.exact[2]) << r.home;
    // A robot more can always stay idle, so the optimum never grows; in these homes it shrinks.
    EXPECT_LT(r.expected_s[1], r.expected_s[0]) << r.home;
    EXPECT_LE(r.expected_s[2], r.expected_s[1] * (1 + 1e-12)) << r.home;
  }
  const std::string csv = TeamStudyCsv(*rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "layout,home,locations,expected_1_s,expected_2_s,expected_3_s,plan_1_ms,plan_2_ms,"
            "plan_3_ms,exact_1,exact_2,exact_3");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  const std::string report = TeamStudyReport(*rows, options);
  EXPECT_NE(report.find("| small | 4 |"), std::string::npos) << report;
  // The same seed gives the same homes and plans.
  auto again = RunTeamStudy(options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ((*again)[3].expected_s[2], (*rows)[3].expected_s[2]);
}

TEST(TeamStudyTest, TwoSimulatedRobotsFindTheTargetsSoonerThanOne) {
  TeamSimulationOptions options;
  options.homes = 1;
  options.layouts = {"small"};
  options.time_scale = 200;
  auto rows = RunTeamSimulation(options);
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  ASSERT_EQ(rows->size(), 3u);
  double mean[3] = {};
  for (int k = 0; k < 3; ++k) {
    const auto& r = (*rows)[k];
    EXPECT_EQ(r.robots, k + 1);
    EXPECT_EQ(r.state, "SUCCEEDED") << r.home << " with " << r.robots;
    ASSERT_EQ(r.found_s.size(), r.targets.size());
    for (const auto& [target, t] : r.found_s) mean[k] += t / r.targets.size();
  }
  // The split of the home: with two robots the targets are found sooner on average.
  EXPECT_LT(mean[1], mean[0]);
  const std::string report = TeamSimulationReport(*rows, options);
  EXPECT_NE(report.find("| small | 1 | 2 | 3 of 3 | 3 |"), std::string::npos) << report;
  const std::string csv = TeamSimulationCsv(*rows);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * 3) << csv;
  options.time_scale = 0;
  EXPECT_EQ(RunTeamSimulation(options).status().code(), StatusCode::kInvalidArgument);
}

TEST(TeamStudyTest, RefusesNoHomesAndAnUnknownLayout) {
  TeamStudyOptions options;
  options.homes = 0;
  EXPECT_FALSE(RunTeamStudy(options).ok());
  options.homes = 1;
  options.layouts = {"castle"};
  EXPECT_FALSE(RunTeamStudy(options).ok());
}

}  // namespace
}  // namespace seekd::experiments
