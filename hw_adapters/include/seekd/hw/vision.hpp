#pragma once
// Image-based detection: a detector that finds the targets in the camera's frame (seekd::vision),
// by their reference images, by their categories or by both, and places them on the furniture;
// and the simulator's camera, which renders what the simulated robot sees so that a whole
// search runs with real recognition.

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "seekd/hw/camera.hpp"
#include "seekd/hw/detector.hpp"
#include "seekd/hw/sim.hpp"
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
  Eigen::Vector2d Locate(const CameraFrame& frame, cv::Point2f pixel) const;

  Camera::Ptr camera_;
  ModelSource models_;
  std::vector<vision::Surface> furniture_;
  VisionDetectorOptions options_;
  CategorySource categories_;
  vision::Recogniser recogniser_;
};

// Where the ray through `pixel` meets a piece of furniture's top: the nearest top plane it hits
// inside its polygon; when it hits none, the nearest point of the polygon nearest to where the
// ray meets that piece's height. nullopt without furniture or when the ray points up.
std::optional<Eigen::Vector2d> PlaceOnFurniture(const vision::Pinhole& k,
                                                const vision::CameraPose& pose, cv::Point2f pixel,
                                                const std::vector<vision::Surface>& furniture);

struct SimCameraOptions {
  vision::Pinhole pinhole;
  double height_m = 1.0;    // above the floor
  double pitch_rad = 0.35;  // tilted down, when no furniture is ahead
  double object_width_m = 0.22;
  double capture_s = 0.3;  // robot time a frame takes
  vision::Conditions conditions{.blur_sigma_px = 0.5, .noise_sd = 2};
  std::uint64_t seed = 1;
};

// The simulator's camera: the objects in view, each shown as its picture standing on the
// furniture (facing the camera, turned by a fixed angle of its own), on a floor with the
// furniture's tops, rendered from the robot's true pose. PNG frames. Its head tilts to the
// nearest furniture ahead (a little above its top), as a searching robot looks at the surface
// it searches; a fixed tilt would miss a bar top above the camera or a low table below it.
class SimCamera final : public Camera {
 public:
  // An object's look (grey), asked at each frame; objects without one (empty) are not drawn.
  using PictureSource = std::function<cv::Mat(const std::string& object)>;
  SimCamera(std::shared_ptr<SimRobot> robot, std::vector<vision::Surface> furniture,
            PictureSource pictures, SimCameraOptions options = {});
  Result<CameraFrame> Capture(Deadline deadline) override;

 private:
  double Tilt(const Pose2D& robot) const;

  std::shared_ptr<SimRobot> robot_;
  std::vector<vision::Surface> furniture_;
  PictureSource pictures_;
  SimCameraOptions options_;
  std::mutex mutex_;  // guards rng_
  std::mt19937_64 rng_;
};

// The camera's pose in a frame, and the frame's intrinsics.
vision::CameraPose PoseOf(const CameraFrame& frame);
vision::Pinhole PinholeOf(const CameraFrame& frame);

}  // namespace seekd::hw
