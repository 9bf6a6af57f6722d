#include "seekd/vision/snapshot.hpp"

#include "seekd/vision/codec.hpp"

#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace seekd::vision {

Result<std::string> Snapshot(const cv::Mat& frame, const std::array<cv::Point2f, 4>& outline,
                             const std::string& label, const SnapshotOptions& options) {
  if (frame.empty()) return Status::InvalidArgument("no frame");
  const double k =
      std::min(1.0, static_cast<double>(options.max_side) / std::max(frame.cols, frame.rows));
  cv::Mat colour;
  if (frame.channels() == 1) {
    cv::cvtColor(frame, colour, cv::COLOR_GRAY2BGR);
  } else {
    colour = frame.clone();
  }
  if (k < 1.0) cv::resize(colour, colour, cv::Size(), k, k, cv::INTER_AREA);
  std::vector<cv::Point> poly;
  for (const auto& p : outline) poly.emplace_back(cvRound(p.x * k), cvRound(p.y * k));
  cv::polylines(colour, poly, true, cv::Scalar(60, 220, 60), 2, cv::LINE_AA);
  // Above the outline's top-left corner, kept inside the picture.
  int baseline = 0;
  const cv::Size text = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &baseline);
  const cv::Point at(std::clamp(poly[0].x, 2, std::max(2, colour.cols - text.width - 2)),
                     std::clamp(poly[0].y - 6, text.height + 2, colour.rows - 4));
  cv::putText(colour, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(60, 220, 60), 1,
              cv::LINE_AA);
  for (int quality = 85; quality >= 25; quality -= 15) {
    SEEKD_ASSIGN_OR_RETURN(auto jpeg, EncodeJpeg(colour, quality));
    if (jpeg.size() <= options.max_bytes) return jpeg;
  }
  return Status::Internal("the snapshot does not fit in " + std::to_string(options.max_bytes) +
                          " bytes");
}

}  // namespace seekd::vision
