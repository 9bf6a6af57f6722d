#pragma once
// Looks for target objects in the robot's current view.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/hw/robot_adapter.hpp"

namespace seekd::hw {

// Where a detection is in its camera frame, px.
struct PixelBox {
  double x = 0, y = 0, width = 0, height = 0;
};

struct Detection {
  std::string object;
  double confidence = 0;           // [0, 1]
  Eigen::Vector2d position{0, 0};  // m, map frame, where the detector places it
  std::string snapshot_jpeg{};     // the evidence, when the detector keeps one
  std::string category{};          // what it was seen as ("mug"); empty for a recognised photo
  std::optional<PixelBox> box{};   // where in the frame; absent for detectors without a camera
  std::optional<double> height_m{};  // m above the floor, when the detector can tell
};

class Detector {
 public:
  using Ptr = std::shared_ptr<Detector>;
  virtual ~Detector() = default;
  // Looks for `targets` for at most budget_s (of the robot's time), returning what it saw; it
  // may return early once something is detected. Empty when nothing was seen.
  [[nodiscard]] virtual Result<std::vector<Detection>> Detect(
      const std::vector<std::string>& targets, double budget_s, Deadline deadline) = 0;
};

}  // namespace seekd::hw
