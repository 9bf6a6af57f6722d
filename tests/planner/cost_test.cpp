// The paper's cost functions: object values, location values and the cost of a step.
#include "seekd/planner/cost.hpp"

#include <gtest/gtest.h>

namespace seekd::planner {
namespace {

using C = PriorCategory;

TEST(CostTest, ObjectValuesPerFunction) {
  // normal and weighted use the category value c; quadratic (c / 4)^2 * 4 = c^2 / 4.
  EXPECT_DOUBLE_EQ(ObjectValue(CostFunction::kNormal, C::kGuaranteed), 3);
  EXPECT_DOUBLE_EQ(ObjectValue(CostFunction::kWeighted, C::kLikely), 2);
  EXPECT_DOUBLE_EQ(ObjectValue(CostFunction::kQuadratic, C::kGuaranteed), 2.25);
  EXPECT_DOUBLE_EQ(ObjectValue(CostFunction::kQuadratic, C::kLikely), 1.0);
  EXPECT_DOUBLE_EQ(ObjectValue(CostFunction::kQuadratic, C::kUnlikely), 0.25);
  EXPECT_DOUBLE_EQ(ObjectValue(CostFunction::kQuadratic, C::kImpossible), 0);
}

TEST(CostTest, CostPerFunction) {
  const C cats[] = {C::kLikely, C::kUnlikely};  // values 2 + 1
  EXPECT_DOUBLE_EQ(LocationValue(CostFunction::kNormal, cats), 3);
  EXPECT_DOUBLE_EQ(LocationValue(CostFunction::kQuadratic, cats), 1.25);
  EXPECT_DOUBLE_EQ(Cost(CostFunction::kNormal, 3, 1.5), 1.5);
  EXPECT_DOUBLE_EQ(Cost(CostFunction::kWeighted, 3, 1.5), 0.6 * 3 - 1.5);
  EXPECT_DOUBLE_EQ(Cost(CostFunction::kQuadratic, 1.25, 1.5), -0.25);
}

}  // namespace
}  // namespace seekd::planner
