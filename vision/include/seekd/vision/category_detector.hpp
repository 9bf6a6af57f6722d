#pragma once
// Finds objects by category (a dog, a mug, a person) rather than by photo: the installed SSD
// MobileNetV2 (model_file.hpp) run through OpenCV (tflite_net.hpp) and decoded (ssd.hpp). Any
// frame size: it is resized to the model's 300 x 300 input, and boxes come back in the frame's
// pixels. Detect() may be called from several threads (one network, one at a time).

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

  // The boxes in a BGR or grey 8-bit frame, best first. INVALID_ARGUMENT for an empty frame or
  // one of another pixel type.
  Result<std::vector<CategoryBox>> Detect(const cv::Mat& frame);

  const std::vector<std::string>& labels() const { return labels_; }

 private:
  CategoryDetector() = default;

  std::vector<std::string> labels_;
  TfliteNet net_;
  std::vector<SsdAnchor> anchors_;
  SsdDecodeOptions decode_;
  std::mutex mutex_;  // cv::dnn::Net::forward is not reentrant
};

}  // namespace seekd::vision
