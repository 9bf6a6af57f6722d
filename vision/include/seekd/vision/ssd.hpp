#pragma once
// The single-shot detector's post-processing: the anchors its outputs are relative to, and the
// decoding of its raw outputs into boxes with a class and a score, one box per object after
// non-maximum suppression. The anchors follow MediaPipe's SsdAnchorsCalculator (the scheme the
// objectron package's SSD MobileNetV2 was trained with): per feature map of a stride, for each
// cell, one anchor per aspect ratio at the layer's scale and one between this scale and the
// next; the lowest layer has three (a small square and two of its scale).

#include <vector>

#include <opencv2/core.hpp>

namespace seekd::vision {

struct SsdAnchor {
  float x = 0, y = 0, w = 0, h = 0;  // centre and size, as shares of the input's width, height
};

struct SsdAnchorOptions {
  int input_width = 300, input_height = 300;
  std::vector<int> strides{16, 32, 64, 128, 256, 512};
  double min_scale = 0.2, max_scale = 0.95;
  std::vector<double> aspect_ratios{1.0, 2.0, 0.5, 3.0, 0.3333};
  bool reduce_boxes_in_lowest_layer = true;
  double interpolated_scale_aspect_ratio = 1.0;  // 0: no anchor between two scales
};

// In the order of the detector's outputs: layer by layer, row by row, cell by cell.
std::vector<SsdAnchor> SsdAnchors(const SsdAnchorOptions& options = {});

struct CategoryBox {
  int label = 0;     // class index in the model's label map
  double score = 0;  // [0, 1]
  cv::Rect2d box;    // in the frame's pixels
};

struct SsdDecodeOptions {
  double x_scale = 10, y_scale = 10, w_scale = 5, h_scale = 5;  // the box coder's
  // Chosen on the category study's tuning split (seekd-lab --category-study, docs/detection.md).
  double min_score = 0.4;
  double nms_iou = 0.45;  // boxes of a class overlapping more than this keep the best
  int background = 0;     // the class that is no object
};

// `boxes` [1, N, 4] (y, x, h, w relative to each anchor) and `scores` [1, N, classes] (logits),
// as the detector gives them, for a frame of `frame` pixels that was resized to the input.
std::vector<CategoryBox> DecodeSsd(const cv::Mat& boxes, const cv::Mat& scores,
                                   const std::vector<SsdAnchor>& anchors, cv::Size frame,
                                   const SsdDecodeOptions& options = {});

// Per class, the boxes that overlap a better one of their class at IoU > nms_iou are dropped;
// the rest, best first.
std::vector<CategoryBox> SuppressOverlaps(std::vector<CategoryBox> boxes, double nms_iou);

}  // namespace seekd::vision
