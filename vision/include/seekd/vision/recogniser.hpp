#pragma once
// Recognises objects in a camera frame by their reference images: local features, a ratio test,
// a robust (USAC) homography and a check that the outline found is a plausible view of a flat
// picture.
// Pure OpenCV: no gRPC, no storage.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "seekd/core/status.hpp"
#include "seekd/vision/codec.hpp"

namespace seekd::vision {

enum class FeatureKind { kSift, kOrb, kAkaze };

// "sift", "orb" or "akaze"; INVALID_ARGUMENT otherwise.
Result<FeatureKind> ParseFeatureKind(std::string_view name);
std::string_view FeatureKindName(FeatureKind kind);

struct RecogniserOptions {
  FeatureKind features = FeatureKind::kSift;
  double ratio = 0.8;            // Lowe's ratio test
  int min_inliers = 8;           // fewer RANSAC inliers is no detection
  double ransac_px = 4.0;        // reprojection threshold, px
  double min_area_px = 300;      // the outline's area in the frame
  int max_reference_side = 400;  // px; larger reference images are scaled down first
  // SIFT keeps the strongest this many reference features; 0 keeps all. Matching costs in
  // proportion, but recall drops: 500 of a 320 px picture's ~800 took the detection study's
  // p50 from 51 to 44 ms and its recall within 2 m from 0.887 to 0.842 (docs/detection.md).
  int max_reference_features = 0;
  // The frame is scaled by this before its features are found (SIFT doubles it first, so 0.5
  // costs a quarter and loses only the finest, interpolated octave).
  double frame_scale = 1.0;
  // The reference image's features are also taken at these scales (ORB's pyramid spans
  // little more than 3x; an object across a room is 5x smaller than its picture).
  std::vector<double> reference_scales{1.0};
  // SIFT's contrast threshold (OpenCV's default 0.04): lower finds more, fainter features
  // (0.03: recall within 2 m 0.907 instead of 0.911, false positives 0.38 % instead of 0.19 %).
  double sift_contrast = 0.04;
  // The homography's robust estimator: false is OpenCV's classic RANSAC (2000 iterations),
  // true its USAC (LO-RANSAC with SPRT), which stops early on hopeless match sets: the study's
  // recall within 2 m 0.911 instead of 0.887, and 0.6 ms instead of 7 ms for 3 objects.
  bool usac = true;
};

// A reference image's features, computed once.
struct ObjectModel {
  std::string object;
  std::string image_id;
  cv::Size size;  // of the (possibly scaled) reference image, px
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

struct Recognition {
  std::string object;
  std::string image_id;  // the reference image that matched
  double confidence = 0;  // [0, 1], from the inlier count and ratio
  int matches = 0;        // after the ratio test
  int inliers = 0;        // of the homography
  std::array<cv::Point2f, 4> corners;  // the reference image's corners in the frame
  cv::Point2f centre;                  // where its centre lands
  // The middle of the outline's lowest edge in the frame: where an upright object stands.
  cv::Point2f foot;
};

class Recogniser {
 public:
  explicit Recogniser(RecogniserOptions options = {});

  // INVALID_ARGUMENT when the image has too few features to be recognised (a plain square).
  Result<ObjectModel> Model(std::string object, std::string image_id, const cv::Mat& grey) const;
  // The best match per object among `models` (one object may have several images); only
  // matches that pass the geometric checks, best first.
  std::vector<Recognition> Find(const cv::Mat& grey_frame,
                                const std::vector<const ObjectModel*>& models) const;
  const RecogniserOptions& options() const { return options_; }

 private:
  struct Features {
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
  };
  Features Extract(const cv::Mat& grey) const;
  static void KeepStrongest(Features& f, int n);
  bool Match(const Features& frame, const ObjectModel& model, Recognition& out) const;

  RecogniserOptions options_;
};

// True when the four corners (in order) make a convex quadrilateral with at least
// min_area_px area whose opposite sides differ by less than 4x: what a flat picture can look
// like under perspective. RANSAC on a few chance matches often yields a twisted or needle shape.
bool PlausibleOutline(const std::array<cv::Point2f, 4>& corners, double min_area_px);

}  // namespace seekd::vision
