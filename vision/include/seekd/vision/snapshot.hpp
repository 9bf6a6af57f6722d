#pragma once
// The evidence of a detection: the frame, scaled down, with the object's outline drawn, as a
// JPEG of bounded size.

#include <array>
#include <string>

#include <opencv2/core.hpp>

#include "seekd/core/status.hpp"

namespace seekd::vision {

struct SnapshotOptions {
  int max_side = 480;            // px, the longer side after scaling
  std::size_t max_bytes = 200'000;
};

// INTERNAL only when even the lowest quality does not fit (it always does at these sizes).
Result<std::string> Snapshot(const cv::Mat& frame, const std::array<cv::Point2f, 4>& outline,
                             const std::string& label, const SnapshotOptions& options = {});

}  // namespace seekd::vision
