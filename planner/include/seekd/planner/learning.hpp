#pragma once
// Learned priors: where an object is, learned from where it was found and where it
// was looked for in vain. Per object, a Dirichlet over the map's locations whose pseudo-counts
// start from the annotated probabilities (times `prior_strength`) and gain, per past search,
// the weight of that search's evidence: 1 at the location where the object was found; for a
// search that did not find it, the object's whereabouts given the misses (each searched
// location scaled by 1 - detection, then normalised), the E-step of EM. Every past search's
// weight halves each `half_life_s`, so a moved object is learned again. The latest sighting
// adds a share `recency` of probability at its location, halving each `recency_half_life_s`
// (objects stay where they were put). The annotated probabilities are an input, never changed.

#include <optional>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/planner/belief.hpp"

namespace seekd::planner {

struct LearningOptions {
  double half_life_s = 7 * 86400.0;  // a week
  double prior_strength = 2.0;       // pseudo-searches the annotated prior is worth
  double recency = 0.25;             // share given to the last sighting when it is new
  double recency_half_life_s = 86400.0;
  // INVALID_ARGUMENT unless half-lives > 0, prior_strength > 0 and 0 <= recency < 1 (all finite).
  [[nodiscard]] Status Validate() const;
};

// One past search for the object: where it was found (a location index), or not found, and the
// locations searched (a miss at each, the one where it was found excepted).
struct SearchEvidence {
  double time_s = 0;
  std::optional<std::size_t> found_at;
  std::vector<std::size_t> searched;
};

// What the evidence amounts to at `now_s`, per location: the Dirichlet's pseudo-counts and its
// mean (the learned probabilities, the recency share included).
struct LearnedPrior {
  std::vector<double> pseudo_counts;
  std::vector<double> probabilities;
  double evidence_weight = 0;  // the decayed number of searches behind it
};

// `annotated`: P(at i) from the categories (LocationProbabilities); its sum may be below 1
// (the rest is "elsewhere", kept as is). Evidence for locations out of range is ignored;
// evidence after `now_s` counts as new.
LearnedPrior Learn(const std::vector<double>& annotated, const std::vector<SearchEvidence>& past,
                   const DetectorModel& detector, const LearningOptions& options, double now_s);

}  // namespace seekd::planner
