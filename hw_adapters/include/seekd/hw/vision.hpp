#pragma once
// Image-based detection: a detector that finds the targets in the camera's frame (seekd::vision),
// by their reference images, by their categories or by both, and places them on the furniture.

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "seekd/hw/camera.hpp"
#include "seekd/hw/detector.hpp"
#include "seekd/vision/category_detector.hpp"
#include "seekd/vision/recogniser.hpp"
#include "seekd/vision/scene.hpp"
#include "seekd/vision/snapshot.hpp"

namespace seekd::hw {

// The reference models of the named objects (an object may have several images; objects with
// none are left out).
using ModelSource = std::function<Result<std::vector<std::shared_ptr<const vision::ObjectModel>>>(
    const std::vector<std::string>& objects)>;

// The category detector and the categories of the named objects (vision/categories.hpp words;
// objects with none are left out).
struct CategorySource {
  std::shared_ptr<vision::CategoryDetector> detector;
  std::function<Result<std::map<std::string, std::vector<std::string>>>(
      const std::vector<std::string>& objects)>
      of;
};

struct VisionDetectorOptions {
  vision::RecogniserOptions recogniser;
  vision::SnapshotOptions snapshot;
  long max_frame_pixels = kMaxFramePixels;
};

// Finds each target by what the detector was given: with reference images only, by its images
// (`detector: opencv`); with categories only, as any object of its categories (`detector:
// category`); with both (`detector: combined`), a target with images and categories is found
// where a recognition of its images lies in a box of its categories ("my mug", not any mug),
// a target with one of the two by that one.
//
// Each detection is placed where the ray through its foot (the middle of the outline's or the
// box's lowest edge) meets the furniture: objects stand on the furniture, and the centre's ray
// would put them up to half a metre behind it (measured in the hw tests).
class VisionDetector final : public Detector {
 public:
  // `furniture`: where detected objects can lie (their top planes). `models` or
  // `categories.detector` may be empty, not both.
  VisionDetector(Camera::Ptr camera, ModelSource models, std::vector<vision::Surface> furniture,
                 VisionDetectorOptions options = {}, CategorySource categories = {});
  Result<std::vector<Detection>> Detect(const std::vector<std::string>& targets, double budget_s,
                                        Deadline deadline) override;

 private:
  struct Wanted;  // what each target is looked for by
  struct Seen;    // what the frame holds
  Result<Wanted> Ask(const std::vector<std::string>& targets) const;
  Result<Seen> Look(const CameraFrame& frame, const Wanted& wanted) const;
  std::vector<Detection> Match(const CameraFrame& frame, const Wanted& wanted,
                               const Seen& seen) const;
  Detection Report(const CameraFrame& frame, const cv::Mat& image, const std::string& object,
                   double confidence, const std::array<cv::Point2f, 4>& outline,
                   cv::Point2f foot, std::string category) const;
  // Where the object at `pixel` stands: on the surface the ray meets, at that surface's height.
  Eigen::Vector3d Locate(const CameraFrame& frame, cv::Point2f pixel) const;

  Camera::Ptr camera_;
  ModelSource models_;
  std::vector<vision::Surface> furniture_;
  VisionDetectorOptions options_;
  CategorySource categories_;
  vision::Recogniser recogniser_;
};

// Where the ray through `pixel` meets a surface of the furniture (a top, or one level of a piece
// with several, each a surface of its own): the nearest plane it hits inside its polygon; when it
// hits none, the nearest point of the polygon nearest to where the ray meets that surface's
// height. z is the surface's height. nullopt without furniture or when the ray points away from
// every surface.
std::optional<Eigen::Vector3d> PlaceOnFurniture(const vision::Pinhole& k,
                                                const vision::CameraPose& pose, cv::Point2f pixel,
                                                const std::vector<vision::Surface>& furniture);

// The camera's pose in a frame, and the frame's intrinsics.
vision::CameraPose PoseOf(const CameraFrame& frame);
vision::Pinhole PinholeOf(const CameraFrame& frame);

}  // namespace seekd::hw
