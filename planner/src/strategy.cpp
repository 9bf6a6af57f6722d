#include "seekd/planner/strategy.hpp"

#include <algorithm>
#include <cmath>

namespace seekd::planner {

std::string_view ToString(Strategy s) {
  switch (s) {
    case Strategy::kStepByStep:
      return "step-by-step";
    case Strategy::kPrecomputedPoints:
      return "precomputed-points";
    case Strategy::kVisitOnly:
      return "visit-only";
  }
  return "step-by-step";
}

std::optional<Strategy> ParseStrategy(std::string_view word) {
  if (word == "step-by-step") return Strategy::kStepByStep;
  if (word == "precomputed-points") return Strategy::kPrecomputedPoints;
  if (word == "visit-only") return Strategy::kVisitOnly;
  return std::nullopt;
}

double EstimateSearchSeconds(Strategy strategy, const StrategyOptions& options,
                             const maps::Polygon& polygon, double speed_mps, double angular_rps,
                             int levels) {
  const double looks = options.look_at_levels ? std::max(1, levels) : 1;
  double perimeter = 0;
  for (size_t i = 0; i < polygon.size(); ++i)
    perimeter += (polygon[(i + 1) % polygon.size()] - polygon[i]).norm();
  switch (strategy) {
    case Strategy::kVisitOnly:
      return 0;
    case Strategy::kStepByStep: {
      const double loop = perimeter + 2 * M_PI * options.approach_distance_m;
      const int stops = std::clamp(static_cast<int>(std::ceil(loop / options.step_m)),
                                   options.min_stops_for_lap, options.max_stops);
      return stops * (looks * options.detect_timeout_s + 2 * options.turn_rad / angular_rps) +
             loop / speed_mps;
    }
    case Strategy::kPrecomputedPoints: {
      const double middle =
          (options.points_band.thresh_min_m + options.points_band.thresh_max_m) / 2;
      const double loop = perimeter + 2 * M_PI * middle;
      return options.precomputed_points * (looks * options.detect_timeout_s + M_PI / angular_rps) +
             loop / speed_mps;
    }
  }
  return 0;
}

}  // namespace seekd::planner
