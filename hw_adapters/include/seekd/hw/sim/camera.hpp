#pragma once
// The simulator's camera, which renders what the simulated robot sees so that a whole search
// runs with real recognition.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "seekd/hw/camera.hpp"
#include "seekd/hw/sim/robot.hpp"
#include "seekd/vision/scene.hpp"

namespace seekd::hw {

struct SimCameraOptions {
  vision::Pinhole pinhole;
  double height_m = 1.0;    // above the floor, for a robot whose head does not tilt
  double pitch_rad = 0.35;  // tilted down, when no furniture is ahead (the same)
  double object_width_m = 0.22;
  double capture_s = 0.3;  // robot time a frame takes
  vision::Conditions conditions{.blur_sigma_px = 0.5, .noise_sd = 2};
  std::uint64_t seed = 1;
};

// The simulator's camera: the objects in view, each shown as its picture standing on the
// furniture (on its level when it has a height; facing the camera, turned by a fixed angle of
// its own), on a floor with the furniture's surfaces, rendered from the robot's true pose. PNG
// frames. A robot whose head tilts (camera_pitch_min_rad < camera_pitch_max_rad) renders from
// its head, camera_height_m up at the pitch the search commanded. A fixed head is mounted
// height_m up and tilts to the nearest furniture ahead (a little above its top), as a searching
// robot looks at the surface it searches; a fixed tilt would miss a bar top above the camera or
// a low table below it.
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

}  // namespace seekd::hw
