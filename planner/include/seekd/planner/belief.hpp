#pragma once
// Probabilities instead of the paper's category sums: a table turns prior categories into
// P(object at location), and a detector model updates that belief by Bayes' rule after each
// look.

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/prior.hpp"
#include "seekd/core/status.hpp"

namespace seekd::planner {

// Category -> weight, normalised per object over the home's locations:
// P(at i) = (1 - elsewhere) * w(c_i) / sum_j w(c_j). "impossible" is always 0.
struct ProbabilityTable {
  double unlikely = 0.2;
  double likely = 0.6;
  double guaranteed = 1.0;
  // Prior probability that the object is on none of the annotated locations (0: it is on one).
  double elsewhere = 0.0;

  double Weight(PriorCategory c) const;
  // INVALID_ARGUMENT unless 0 <= unlikely <= likely <= guaranteed <= 1, guaranteed > 0 and
  // 0 <= elsewhere < 1.
  [[nodiscard]] Status Validate() const;
};

// One object's P(at i) from its category at each location. All zero when every category is
// impossible.
std::vector<double> LocationProbabilities(std::span<const PriorCategory> categories,
                                          const ProbabilityTable& table);

// What a look at a location can tell: the detector sees the object, when it is there, with
// probability `detection`; it reports one that is not there with probability `false_alarm`.
struct DetectorModel {
  double detection = 0.9;
  double false_alarm = 0.05;
  // INVALID_ARGUMENT unless 0 < detection <= 1, 0 <= false_alarm < detection.
  [[nodiscard]] Status Validate() const;
};

// Where one object is: P(at i) per location, and the rest, 1 - sum, for "elsewhere".
class Belief {
 public:
  Belief() = default;
  explicit Belief(std::vector<double> p) : p_(std::move(p)) {}

  const std::vector<double>& p() const { return p_; }
  double elsewhere() const;

  // Location j was searched and the object not seen: P(miss | at j) = 1 - detection, P(miss |
  // elsewhere) = 1 - false_alarm. Lowers j, raises every other place.
  void Miss(size_t j, const DetectorModel& model);
  // The object was reported at j (e.g. below the acceptance threshold, so the search goes on):
  // P(report | at j) = detection, P(report | elsewhere) = false_alarm. Raises j.
  void Detection(size_t j, const DetectorModel& model);

 private:
  void Update(size_t j, double at_j, double not_at_j);
  std::vector<double> p_;
};

// The belief over a home during a search: location id -> P(target k there), in the targets'
// order.
using BeliefTable = std::map<std::string, std::vector<double>>;

// What one look at a location showed of one target.
enum class LookOutcome {
  kMiss,           // not seen: Belief::Miss
  kWeakDetection,  // reported below the acceptance threshold: Belief::Detection
  kFound,          // accepted: nothing is left to find, so its column becomes all zero
};

// Bayes' rule for every target after a look at `location_id`, outcomes[k] for target k. A
// location the table does not hold leaves the misses and detections out (nothing to update at
// it) but still zeroes the found targets' columns.
void UpdateAfterLook(BeliefTable& belief, std::string_view location_id,
                     std::span<const LookOutcome> outcomes, const DetectorModel& model);

}  // namespace seekd::planner
