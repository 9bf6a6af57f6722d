#pragma once
// The detector on photographs it never learnt from. Each object is learnt from one photo (its
// reference) and looked for in another photo of it taken from elsewhere (its view), whose outline
// was measured by hand or published with the pair (data/images/study/views.json). A frame is a
// real photo that shows none of the objects, with, in most frames, one object's view pasted in
// at 50-220 px wide, turned up to 15 degrees, under one of the rendered study's conditions. Every
// object is looked for in every frame, so a frame may hold several false reports: false
// positives are counted per frame. The frames alternate between two splits with disjoint
// background photos: the threshold is chosen on the tuning split and reported on the other.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "seekd/core/status.hpp"
#include "seekd/vision/recogniser.hpp"

namespace seekd::experiments {

// An object of the study: what the recogniser learns, and the other photo where it is looked for.
struct PhotoObject {
  std::string name;
  cv::Mat reference;                  // grey; the outline rectified when the reference has one
  cv::Mat view;                       // grey, the whole other photo
  std::vector<cv::Point2f> outline;   // the object's corners in `view`
};

// Reads `images_dir`/study/views.json and the photos it names. INVALID_ARGUMENT (naming the file
// and the object) for a missing photo or an outline that is not four points.
Result<std::vector<PhotoObject>> LoadPhotoObjects(const std::string& images_dir);

struct PhotoStudyOptions {
  int frames = 400;
  std::uint64_t seed = 1;
  vision::RecogniserOptions recogniser;
  std::string images_dir;       // with study/views.json and study/negatives/*.jpg
  double object_share = 0.7;    // of the frames that show an object
  double max_fp_per_frame = 0.01;  // what the chosen threshold may cost on the tuning split
  int samples = 0;  // frames kept as pictures (the true outline drawn), from the first
};

struct PhotoReport {  // one object the recogniser reported in a frame
  std::string object;
  double confidence = 0;
  bool correct = false;  // the object shown, its centre inside the object's true outline
};

struct PhotoFrame {
  bool tuning = false;     // which split
  std::string condition;   // one of kDetectionConditions
  std::string background;  // the negative photo's file name
  std::string shown;       // the object pasted in, or ""
  double width_px = 0;     // the object's width in the frame
  std::vector<PhotoReport> reports;
  double latency_ms = 0;
};

struct PhotoStudy {
  std::vector<PhotoFrame> frames;
  double threshold = 0;  // chosen on the tuning split
  int objects = 0;       // looked for in each frame
  std::vector<cv::Mat> samples;  // colour, the true outline green, reports red
};

Result<PhotoStudy> RunPhotoStudy(const PhotoStudyOptions& options);

struct PhotoRates {
  int frames = 0, with_object = 0;
  double recall = 0;             // frames whose object was reported where it is
  double fp_per_frame = 0;       // false reports (another object, or the right one elsewhere)
  double frames_with_fp = 0;     // share of frames with at least one false report
};
// Over the frames for which `keep` holds, reporting at confidence >= t.
template <typename Keep>
PhotoRates PhotoRatesAt(const std::vector<PhotoFrame>& frames, double t, Keep keep) {
  PhotoRates r;
  int hits = 0, false_reports = 0, noisy = 0;
  for (const auto& f : frames) {
    if (!keep(f)) continue;
    ++r.frames;
    if (!f.shown.empty()) ++r.with_object;
    int wrong = 0;
    for (const auto& rep : f.reports) {
      if (rep.confidence < t) continue;
      if (rep.correct) ++hits;
      else ++wrong;
    }
    false_reports += wrong;
    if (wrong > 0) ++noisy;
  }
  r.recall = r.with_object ? static_cast<double>(hits) / r.with_object : 0;
  r.fp_per_frame = r.frames ? static_cast<double>(false_reports) / r.frames : 0;
  r.frames_with_fp = r.frames ? static_cast<double>(noisy) / r.frames : 0;
  return r;
}

// The highest threshold keeping the best recall reachable on `frames` with at most
// `max_fp_per_frame` false reports per frame.
double ChoosePhotoThreshold(const std::vector<PhotoFrame>& frames, double max_fp_per_frame);

std::string PhotoStudyCsv(const PhotoStudy& study);
std::string PhotoStudyReport(const PhotoStudy& study, const PhotoStudyOptions& options);

}  // namespace seekd::experiments
