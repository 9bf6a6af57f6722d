#pragma once
// Finds objects by category (a dog, a mug, a person) rather than by photo: the installed SSD
// MobileNetV2 (model_file.hpp) run through OpenCV (tflite_net.hpp) and decoded (ssd.hpp). Any
// frame size: it is resized to the model's 300 x 300 input, and boxes come back in the frame's
// pixels. Detect() may be called from several threads (one network, one at a time).
//
// Small objects: the model sees the frame at 300 x 300, so a person 30 px wide in a 768 px frame
// is 12 px to it and missed. With tiles = n the frame is also cut into n x n overlapping tiles
// (each a quarter larger than 1/n of it), each run at the model's input; a tile's box that runs
// over its inner edge is dropped (the whole frame or a neighbour sees that object whole), and
// the boxes of all passes are merged by non-maximum suppression. It costs 1 + n^2 passes.

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "seekd/core/status.hpp"
#include "seekd/vision/model_file.hpp"
#include "seekd/vision/ssd.hpp"
#include "seekd/vision/tflite_net.hpp"

namespace seekd::vision {

class CategoryDetector {
 public:
  // Reads, checks and builds the model; the errors of ReadModel, ReadTfliteGraph and BuildNet.
  static Result<std::unique_ptr<CategoryDetector>> Load(const std::filesystem::path& models_dir,
                                                        const ModelSpec& spec = OidV4Detector(),
                                                        SsdDecodeOptions decode = {});

  static constexpr int kMaxTiles = 4;

  // The boxes in a BGR or grey 8-bit frame, best first. INVALID_ARGUMENT for an empty frame,
  // one of another pixel type, or tiles outside 1..kMaxTiles.
  Result<std::vector<CategoryBox>> Detect(const cv::Mat& frame, int tiles = 1);

  // The n x n tiles of a frame (n >= 2), row by row.
  static std::vector<cv::Rect> Tiles(cv::Size frame, int n);

  const std::vector<std::string>& labels() const { return labels_; }

 private:
  CategoryDetector() = default;
  Result<std::vector<CategoryBox>> Pass(const cv::Mat& bgr);  // one run of the network
  static bool CutByTile(const cv::Rect2d& box, const cv::Rect& tile, cv::Size frame);

  std::vector<std::string> labels_;
  TfliteNet net_;
  std::vector<SsdAnchor> anchors_;
  SsdDecodeOptions decode_;
  std::mutex mutex_;  // cv::dnn::Net::forward is not reentrant
};

}  // namespace seekd::vision
