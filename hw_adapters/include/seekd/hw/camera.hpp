#pragma once
// A camera on the robot: one frame on request, with what it takes to place what is seen in it
// on the map (the pinhole intrinsics and the camera's pose in the map frame).

#include <memory>
#include <string>

#include "seekd/core/status.hpp"
#include "seekd/hw/robot_adapter.hpp"

namespace seekd::hw {

struct CameraFrame {
  std::string data;        // encoded image
  std::string media_type;  // "image/png" or "image/jpeg"
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // px
  // The camera's pose in the map frame: position (m) and orientation (unit quaternion).
  double x = 0, y = 0, z = 0, qx = 0, qy = 0, qz = 0, qw = 1;
  double stamp_s = 0;  // robot time when it was taken
};

// The most pixels a frame may have (a 12-megapixel camera's).
inline constexpr long kMaxFramePixels = 4096L * 3072;

// OK for a frame whose pixels and geometry can be used: data, a size of 1 to 16,384 px a side
// and at most max_pixels in all, finite intrinsics with fx, fy > 0, a finite camera position
// and a unit quaternion. INVALID_ARGUMENT naming what is wrong otherwise.
[[nodiscard]] Status CheckFrame(const CameraFrame& frame, long max_pixels = kMaxFramePixels);

class Camera {
 public:
  using Ptr = std::shared_ptr<Camera>;
  virtual ~Camera() = default;
  // The newest frame; UNAVAILABLE when none has come (yet).
  [[nodiscard]] virtual Result<CameraFrame> Capture(Deadline deadline) = 0;
};

}  // namespace seekd::hw
