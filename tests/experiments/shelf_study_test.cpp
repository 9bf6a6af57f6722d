// The shelf study on a few homes: both variants search the same homes for the same targets,
// searching level by level finds what lies on low shelves where the flat search does not, the
// study is reproducible, and options out of range are refused.
#include "seekd/experiments/shelf_study.hpp"

#include <gtest/gtest.h>

#include <set>

namespace seekd::experiments {
namespace {

int Found(const ShelfStudy& study, const std::string& variant, const std::string& level) {
  int n = 0;
  for (const auto& f : study.finds) n += f.variant == variant && f.level == level && f.found;
  return n;
}

TEST(ShelfStudyTest, LevelByLevelFindsWhatTheFlatSearchMissesOnLowShelves) {
  ShelfStudyOptions options;
  options.homes = 6;
  options.seed = 4;
  auto study = RunShelfStudy(options);
  ASSERT_TRUE(study.ok()) << study.status().ToString();
  ASSERT_FALSE(study->finds.empty());
  std::multiset<std::string> flat, levels;
  for (const auto& f : study->finds) {
    EXPECT_TRUE(f.level == "low" || f.level == "middle" || f.level == "top") << f.level;
    (f.variant == "flat" ? flat : levels).insert(std::to_string(f.home) + f.object);
  }
  EXPECT_EQ(flat, levels);  // the same targets in the same homes
  int low = 0;
  for (const auto& f : study->finds) low += f.variant == "levels" && f.level == "low";
  ASSERT_GT(low, 0);
  // From 1.5 m up at its resting 20 degrees the head sees nothing of a low shelf close by.
  EXPECT_EQ(Found(*study, "flat", "low"), 0);
  EXPECT_GT(Found(*study, "levels", "low"), 0);
  for (const char* level : {"low", "middle", "top"}) {
    EXPECT_GE(Found(*study, "levels", level), Found(*study, "flat", level)) << level;
  }
  auto again = RunShelfStudy(options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(ShelfStudyCsv(*again).substr(0, ShelfStudyCsv(*again).find("\n\n")),
            ShelfStudyCsv(*study).substr(0, ShelfStudyCsv(*study).find("\n\n")));
  EXPECT_NE(ShelfStudyReport(*study, options).find("| levels |"), std::string::npos);
}

TEST(ShelfStudyTest, OptionsOutOfRangeAreRefused) {
  ShelfStudyOptions options;
  options.homes = 0;
  EXPECT_EQ(RunShelfStudy(options).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace seekd::experiments
