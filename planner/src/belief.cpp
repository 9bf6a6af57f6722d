#include "seekd/planner/belief.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace seekd::planner {

double ProbabilityTable::Weight(PriorCategory c) const {
  switch (c) {
    case PriorCategory::kImpossible:
      return 0;
    case PriorCategory::kUnlikely:
      return unlikely;
    case PriorCategory::kLikely:
      return likely;
    case PriorCategory::kGuaranteed:
      return guaranteed;
  }
  return 0;
}

Status ProbabilityTable::Validate() const {
  const bool finite = std::isfinite(unlikely) && std::isfinite(likely) &&
                      std::isfinite(guaranteed) && std::isfinite(elsewhere);
  if (!finite || unlikely < 0 || likely < unlikely || guaranteed < likely || guaranteed > 1 ||
      guaranteed <= 0) {
    return Status::InvalidArgument(
        "category probabilities must satisfy 0 <= unlikely <= likely <= guaranteed <= 1 with "
        "guaranteed > 0");
  }
  if (elsewhere < 0 || elsewhere >= 1) {
    return Status::InvalidArgument("the probability of 'elsewhere' must be in [0, 1)");
  }
  return Status::Ok();
}

std::vector<double> LocationProbabilities(std::span<const PriorCategory> categories,
                                          const ProbabilityTable& table) {
  std::vector<double> p;
  p.reserve(categories.size());
  for (PriorCategory c : categories) p.push_back(table.Weight(c));
  const double sum = std::accumulate(p.begin(), p.end(), 0.0);
  if (sum > 0) {
    for (double& v : p) v *= (1 - table.elsewhere) / sum;
  }
  return p;
}

Status DetectorModel::Validate() const {
  if (!(detection > 0 && detection <= 1)) {
    return Status::InvalidArgument("detection probability must be in (0, 1]");
  }
  if (!(false_alarm >= 0 && false_alarm < detection)) {
    return Status::InvalidArgument(
        "false alarm rate must be in [0, detection probability): a report must mean something");
  }
  return Status::Ok();
}

double Belief::elsewhere() const {
  return std::max(0.0, 1 - std::accumulate(p_.begin(), p_.end(), 0.0));
}

void Belief::Update(size_t j, double at_j, double not_at_j) {
  if (j >= p_.size()) return;
  // Bayes: P(i | obs) = P(obs | i) P(i) / sum_k P(obs | k) P(k), with "elsewhere" as a state.
  const double rest = elsewhere();
  double z = rest * not_at_j;
  for (size_t i = 0; i < p_.size(); ++i) z += p_[i] * (i == j ? at_j : not_at_j);
  if (z <= 0) return;
  for (size_t i = 0; i < p_.size(); ++i) p_[i] *= (i == j ? at_j : not_at_j) / z;
}

void Belief::Miss(size_t j, const DetectorModel& model) {
  Update(j, 1 - model.detection, 1 - model.false_alarm);
}

void Belief::Detection(size_t j, const DetectorModel& model) {
  Update(j, model.detection, model.false_alarm);
}

void UpdateAfterLook(BeliefTable& belief, std::string_view location_id,
                     std::span<const LookOutcome> outcomes, const DetectorModel& model) {
  std::vector<std::string_view> ids;
  for (const auto& [id, p] : belief) ids.push_back(id);
  const auto at = std::find(ids.begin(), ids.end(), location_id);
  const size_t j = static_cast<size_t>(at - ids.begin());
  for (size_t t = 0; t < outcomes.size(); ++t) {
    std::vector<double> column;
    for (const auto& [id, p] : belief) column.push_back(p.at(t));
    if (outcomes[t] == LookOutcome::kFound) {
      std::fill(column.begin(), column.end(), 0.0);
    } else if (at != ids.end()) {
      Belief b(std::move(column));
      if (outcomes[t] == LookOutcome::kWeakDetection) {
        b.Detection(j, model);
      } else {
        b.Miss(j, model);
      }
      column = b.p();
    }
    size_t i = 0;
    for (auto& [id, p] : belief) p[t] = column[i++];
  }
}

}  // namespace seekd::planner
