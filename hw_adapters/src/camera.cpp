#include "seekd/hw/camera.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

namespace seekd::hw {
namespace {

// How far a frame's quaternion may be from unit length: float precision of drivers and tf.
constexpr double kQuaternionTolerance = 1e-3;
constexpr int kMaxSide = 16384;

bool Finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

// A NaN or a zero quaternion would place a detection nowhere; a 30,000 px side or a claimed
// size of zero would be decoded before anything noticed.
Status CheckFrame(const CameraFrame& f, long max_pixels) {
  if (f.data.empty()) return Status::InvalidArgument("a frame without data");
  if (f.width < 1 || f.height < 1 || f.width > kMaxSide || f.height > kMaxSide ||
      static_cast<long>(f.width) * f.height > max_pixels) {
    return Status::InvalidArgument(fmt::format(
        "a frame of {} x {} px (1 to {} px a side and at most {} pixels are read)", f.width,
        f.height, kMaxSide, max_pixels));
  }
  if (!Finite({f.fx, f.fy, f.cx, f.cy}) || !(f.fx > 0 && f.fy > 0)) {
    return Status::InvalidArgument(fmt::format(
        "a frame with impossible intrinsics (fx {}, fy {}, cx {}, cy {}; fx, fy must be > 0)",
        f.fx, f.fy, f.cx, f.cy));
  }
  if (!Finite({f.x, f.y, f.z})) {
    return Status::InvalidArgument("a frame whose camera position is not a number");
  }
  const double norm = std::sqrt(f.qx * f.qx + f.qy * f.qy + f.qz * f.qz + f.qw * f.qw);
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > kQuaternionTolerance) {
    return Status::InvalidArgument(fmt::format(
        "a frame whose camera orientation is not a unit quaternion (qx {}, qy {}, qz {}, qw {})",
        f.qx, f.qy, f.qz, f.qw));
  }
  return Status::Ok();
}

}  // namespace seekd::hw
