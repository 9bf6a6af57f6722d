#pragma once
// The paper's cost functions (eqs. 2.1, 2.5, 2.6).

#include <optional>
#include <span>
#include <string_view>

#include "seekd/core/prior.hpp"

namespace seekd::planner {

enum class CostFunction {
  kNormal,     // cost_i = prob_i - d                   (eq. 2.1)
  kWeighted,   // cost_i = w * prob_i - d, w = 0.6      (eq. 2.5)
  kQuadratic,  // cost_i = prob_i - d with value_o = (c_o / 4)^2 * 4   (eq. 2.6)
  // Not a greedy cost: the expected-time planner (expected_time.hpp) orders the locations.
  // Its ObjectValue is the category, as for kNormal.
  kExpectedTime,
};
std::string_view ToString(CostFunction f);
// "normal", "weighted", "quadratic", "expected_time" (or "expected-time").
std::optional<CostFunction> ParseCostFunction(std::string_view word);

// The value of one object's category under the function: c for normal and weighted,
// (c / 4)^2 * 4 = c^2 / 4 for quadratic.
double ObjectValue(CostFunction f, PriorCategory category);

// prob_i: the sum of the targets' values at one location.
double LocationValue(CostFunction f, std::span<const PriorCategory> target_categories);

// cost_i from prob_i and the distance d (m, used as a number as in the paper). `weight` applies
// to kWeighted only.
double Cost(CostFunction f, double prob, double distance_m, double weight = 0.6);

}  // namespace seekd::planner
