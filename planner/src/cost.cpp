#include "seekd/planner/cost.hpp"

namespace seekd::planner {

std::string_view ToString(CostFunction f) {
  switch (f) {
    case CostFunction::kNormal:
      return "normal";
    case CostFunction::kWeighted:
      return "weighted";
    case CostFunction::kQuadratic:
      return "quadratic";
    case CostFunction::kExpectedTime:
      return "expected_time";
  }
  return "normal";
}

std::optional<CostFunction> ParseCostFunction(std::string_view word) {
  if (word == "normal") return CostFunction::kNormal;
  if (word == "weighted") return CostFunction::kWeighted;
  if (word == "quadratic") return CostFunction::kQuadratic;
  if (word == "expected_time" || word == "expected-time") return CostFunction::kExpectedTime;
  return std::nullopt;
}

double ObjectValue(CostFunction f, PriorCategory category) {
  const double c = CategoryValue(category);
  if (f == CostFunction::kQuadratic) return (c / 4.0) * (c / 4.0) * 4.0;
  return c;
}

double LocationValue(CostFunction f, std::span<const PriorCategory> target_categories) {
  double sum = 0;
  for (PriorCategory c : target_categories) sum += ObjectValue(f, c);
  return sum;
}

double Cost(CostFunction f, double prob, double distance_m, double weight) {
  if (f == CostFunction::kWeighted) return weight * prob - distance_m;
  return prob - distance_m;
}

}  // namespace seekd::planner
