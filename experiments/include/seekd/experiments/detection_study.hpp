#pragma once
// The detector on generated frames: the reference objects seen by the simulated
// camera from random distances and angles, under blur, noise, a lighting change or 30 %
// occlusion, beside distractor pictures; recall and false positives per condition and
// confidence threshold, and the threshold chosen from them.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/vision/recogniser.hpp"
#include "seekd/vision/scene.hpp"

namespace seekd::experiments {

// The frames' conditions, in the order frames take them.
inline const std::vector<std::string> kDetectionConditions{"clean", "blur", "noise", "lighting",
                                                           "occluded"};

// The image conditions of a frame under the named condition (clean frames still get 0.5 px of
// blur and noise of 2 grey levels), drawn from `rng`.
vision::Conditions ConditionsFor(const std::string& name, std::mt19937_64& rng);

struct DetectionStudyOptions {
  int frames = 600;
  std::uint64_t seed = 1;
  vision::RecogniserOptions recogniser;
  std::string images_dir;        // with objects/*.jpg and distractors/*.jpg
  double object_width_m = 0.22;  // the pictures' width on the furniture
};

// One target checked in one frame.
struct DetectionCheck {
  std::string condition;  // clean, blur, noise, lighting, occluded
  double distance_m = 0;  // camera to the object in view
  std::string target;
  bool present = false;    // the target is in the frame
  double confidence = 0;   // the detector's, 0 when it reported nothing
  bool correct = false;    // reported where the target really is
};

struct DetectionStudy {
  std::vector<DetectionCheck> checks;
  std::vector<double> latency_ms;  // Find() per frame, 3 targets
};

Result<DetectionStudy> RunDetectionStudy(const DetectionStudyOptions& options);

struct Rates {
  double recall = 0, false_positive = 0;
  int present = 0, absent = 0;
};
// Over the checks for which `keep` holds, at confidence threshold t.
template <typename Keep>
Rates RatesAt(const std::vector<DetectionCheck>& checks, double t, Keep keep) {
  Rates r;
  int hits = 0, false_reports = 0;
  for (const auto& c : checks) {
    if (!keep(c)) continue;
    const bool reported = c.confidence > 0 && c.confidence >= t;
    if (c.present) {
      ++r.present;
      if (reported && c.correct) ++hits;
      if (reported && !c.correct) ++false_reports;
    } else {
      ++r.absent;
      if (reported) ++false_reports;
    }
  }
  r.recall = r.present ? static_cast<double>(hits) / r.present : 0;
  r.false_positive = (r.present + r.absent)
                         ? static_cast<double>(false_reports) / (r.present + r.absent)
                         : 0;
  return r;
}

// The highest threshold that keeps the best recall reachable with at most max_fp false
// positives over all checks.
double ChooseThreshold(const std::vector<DetectionCheck>& checks, double max_fp);

std::string DetectionStudyCsv(const DetectionStudy& study);
std::string DetectionStudyReport(const DetectionStudy& study, const DetectionStudyOptions& options);
// Recall and false-positive rate against the threshold, one curve per condition (PNG).
std::string DrawDetectionCurves(const DetectionStudy& study, double chosen,
                                const std::string& path);

}  // namespace seekd::experiments
