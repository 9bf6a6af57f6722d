#include "seekd/planner/learning.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace seekd::planner {
namespace {

double Decay(double age_s, double half_life_s) {
  return std::exp2(-std::max(0.0, age_s) / half_life_s);
}

// Where the object was during a search that did not find it, from the current mean: each
// searched location's share scaled by the chance of missing it there.
std::vector<double> WhereaboutsGivenMisses(const std::vector<double>& mean, const SearchEvidence& e,
                                           const DetectorModel& detector) {
  std::vector<double> q = mean;
  for (std::size_t j : e.searched) {
    if (j < q.size()) q[j] *= 1 - detector.detection;
  }
  const double total = std::accumulate(q.begin(), q.end(), 0.0);
  if (total <= 0) return std::vector<double>(q.size(), 0.0);
  for (double& v : q) v /= total;
  return q;
}

std::vector<double> Normalised(const std::vector<double>& counts, double mass) {
  const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
  std::vector<double> p(counts.size(), 0.0);
  if (total <= 0) return p;
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = mass * counts[i] / total;
  return p;
}

}  // namespace

Status LearningOptions::Validate() const {
  const bool finite = std::isfinite(half_life_s) && std::isfinite(prior_strength) &&
                      std::isfinite(recency) && std::isfinite(recency_half_life_s);
  if (!finite || half_life_s <= 0 || recency_half_life_s <= 0) {
    return Status::InvalidArgument("learning half-lives must be positive numbers of seconds");
  }
  if (prior_strength <= 0) {
    return Status::InvalidArgument("the annotated prior's strength must be positive");
  }
  if (recency < 0 || recency >= 1) {
    return Status::InvalidArgument("the last sighting's share must be in [0, 1)");
  }
  return Status::Ok();
}

LearnedPrior Learn(const std::vector<double>& annotated, const std::vector<SearchEvidence>& past,
                   const DetectorModel& detector, const LearningOptions& options, double now_s) {
  const double mass = std::accumulate(annotated.begin(), annotated.end(), 0.0);
  LearnedPrior out;
  out.pseudo_counts = Normalised(annotated, options.prior_strength);
  std::vector<const SearchEvidence*> ordered;
  for (const auto& e : past) ordered.push_back(&e);
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const auto* a, const auto* b) { return a->time_s < b->time_s; });
  const SearchEvidence* last_sighting = nullptr;
  for (const SearchEvidence* e : ordered) {
    const double w = Decay(now_s - e->time_s, options.half_life_s);
    if (e->found_at && *e->found_at < annotated.size()) {
      out.pseudo_counts[*e->found_at] += w;
      last_sighting = e;
    } else if (!e->found_at) {
      const auto q = WhereaboutsGivenMisses(Normalised(out.pseudo_counts, 1), *e, detector);
      for (std::size_t i = 0; i < q.size(); ++i) out.pseudo_counts[i] += w * q[i];
    } else {
      continue;
    }
    out.evidence_weight += w;
  }
  out.probabilities = Normalised(out.pseudo_counts, mass);
  if (last_sighting != nullptr && mass > 0) {
    const double r =
        options.recency * Decay(now_s - last_sighting->time_s, options.recency_half_life_s);
    for (double& p : out.probabilities) p *= 1 - r;
    out.probabilities[*last_sighting->found_at] += r * mass;
  }
  return out;
}

}  // namespace seekd::planner
