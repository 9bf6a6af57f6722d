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
    // A slower robot 2: the exact split at each one's speed is the optimum at the true speeds,
    // so the split as if both were equally fast is never sooner; and the slower robot costs.
    EXPECT_LE(r.paced_s, r.unpaced_s * (1 + 1e-12)) << r.home;
    EXPECT_GT(r.paced_s, r.expected_s[1]) << r.home;
  }
  const std::string csv = TeamStudyCsv(*rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "layout,home,locations,expected_1_s,expected_2_s,expected_3_s,plan_1_ms,plan_2_ms,"
            "plan_3_ms,exact_1,exact_2,exact_3,paced_2_s,unpaced_2_s");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  const std::string report = TeamStudyReport(*rows, options);
  EXPECT_NE(report.find("| small | 4 |"), std::string::npos) << report;
  EXPECT_NE(report.find("## Two robots of different paces"), std::string::npos) << report;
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
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ((*rows)[k].robots, k + 1);
    EXPECT_EQ((*rows)[k].targets.size(), 3u);
  }
  // The split of the home: the targets both one and two robots found, two find sooner on
  // average. (Which targets a paced simulator finds can depend on the machine's load: under the
  // sanitizers a look may come too late; the comparison takes those found by both.)
  double one = 0, two = 0;
  int both = 0;
  for (const auto& [target, t] : (*rows)[0].found_s) {
    const auto other = (*rows)[1].found_s.find(target);
    if (other == (*rows)[1].found_s.end()) continue;
    one += t, two += other->second, ++both;
  }
  ASSERT_GT(both, 0) << "no target found by both one and two robots";
  EXPECT_LT(two, one);
  const std::string report = TeamSimulationReport(*rows, options);
  EXPECT_NE(report.find("| small | 1 | 2 | "), std::string::npos) << report;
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
