#pragma once
// The category detector on real photographs nobody here took (data/images/categories/): photos
// from Debian's packages with the boxes of what they show written down by looking
// (study.json), and photos that show none of the categories (negatives/). Per category, the
// precision and recall at IoU >= 0.5; on the negatives, the false positives per image; both at
// a range of score thresholds. The photos are in two splits: the threshold is chosen on the
// tuning split and measured on the reported one, so that no figure is read on the photos it was
// chosen on.

#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "seekd/core/status.hpp"
#include "seekd/vision/category_detector.hpp"

namespace seekd::experiments {

struct TruthBox {
  std::string category;  // a vision/categories.hpp word
  cv::Rect2d box;        // px
  bool ignore = false;   // found or not, it counts neither way
};

struct StudyImage {
  std::string file;  // relative to the categories folder
  std::string source;
  std::vector<TruthBox> boxes;  // empty for a negative
  bool negative = false;
  bool reported = false;  // the reported split; else the tuning split
};

// Reads `categories_dir`/study.json and lists `categories_dir`/negatives/{tuning,reported}/*.jpg.
// INVALID_ARGUMENT naming the file for a photo that is missing, a split that is neither
// "tuning" nor "reported", a category that is not known, or a box that is empty or outside its
// photo.
Result<std::vector<StudyImage>> LoadCategoryStudy(const std::string& categories_dir);

struct Scored {
  std::string category;
  double score = 0;
  cv::Rect2d box;
};

struct ImageOutcome {
  StudyImage image;
  std::vector<Scored> detections;  // every box of a category's label, at any score kept
  double latency_ms = 0;
};

// Runs `detector` (load it with a low min_score to see the whole curve) on every photo, with
// `tiles` as CategoryDetector::Detect takes it.
Result<std::vector<ImageOutcome>> RunCategoryStudy(const std::vector<StudyImage>& images,
                                                   const std::string& categories_dir,
                                                   vision::CategoryDetector& detector,
                                                   int tiles = 1);

// The outcomes of one split.
std::vector<ImageOutcome> Split(const std::vector<ImageOutcome>& outcomes, bool reported);

// The score threshold chosen on `tuning`: of 0.20, 0.25, ... 0.80, the one with the highest
// recall while precision >= 0.8 and false positives per negative photo <= 0.05 (half the
// target, a margin for photos not seen); the higher one on a tie; 0.5 when none qualifies.
double ChooseThreshold(const std::vector<ImageOutcome>& tuning);

struct Counts {
  int tp = 0, fp = 0, fn = 0;
  double Precision() const { return tp + fp > 0 ? static_cast<double>(tp) / (tp + fp) : 0; }
  double Recall() const { return tp + fn > 0 ? static_cast<double>(tp) / (tp + fn) : 0; }
};

// The counts per category over the photos with boxes, keeping detections scoring >= threshold:
// each is matched, best first, to the true box of its category it overlaps most at IoU >= 0.5
// not matched yet; one that matches none is ignored when at least half of it lies in an ignore
// box of its category, and a false positive otherwise. "all" sums them.
std::map<std::string, Counts> CountAt(const std::vector<ImageOutcome>& outcomes, double threshold);

// False positives per negative photo at `threshold`.
double FalsePositivesPerNegative(const std::vector<ImageOutcome>& outcomes, double threshold);

// The detector against the object's size: each true box's photo shrunk by a series of scales,
// centred on a mid-grey frame of the photo's size; a box counts as detected at a scale when a
// detection of its category scoring >= threshold overlaps the shrunk box at IoU >= 0.5.
struct SizeSample {
  std::string category;
  double width_share = 0;  // the box's width over the frame's
  bool detected = false;
};
Result<std::vector<SizeSample>> RunSizeStudy(const std::vector<StudyImage>& images,
                                             const std::string& categories_dir,
                                             vision::CategoryDetector& detector,
                                             double threshold);

// P(detected) per octave of width share (2-4 %, 4-8 %, ... 64-100 % of the frame's width).
struct CurvePoint {
  double width_share = 0;  // the octave's geometric middle
  double probability = 0;
  int samples = 0;
};
std::vector<CurvePoint> SizeCurve(const std::vector<SizeSample>& samples);

// The table the simulator's coin toss reads (hw::SimOptions::detection_curve): the curve, and
// as its false alarm rate the false positives per photo over every photo of the study.
std::string DetectorCurveJson(const std::vector<CurvePoint>& curve,
                              const std::vector<ImageOutcome>& outcomes, double threshold);

// The report: per detector setting (whole frame; tiled), the tuning split's curve, the threshold
// chosen on it and the reported split's figures at that threshold.
struct StudyRun {
  std::string name;  // "whole frame", "2 x 2 tiles"
  int tiles = 1;
  std::vector<ImageOutcome> outcomes;
};
std::string CategoryStudyCsv(const std::vector<StudyRun>& runs);
std::string CategoryStudyReport(const std::vector<StudyRun>& runs,
                                const std::vector<CurvePoint>& size_curve, double threshold);

}  // namespace seekd::experiments
