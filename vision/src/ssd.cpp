#include "seekd/vision/ssd.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <opencv2/dnn.hpp>

namespace seekd::vision {

namespace {

double ScaleOf(const SsdAnchorOptions& o, std::size_t layer) {
  const std::size_t n = o.strides.size();
  if (n == 1) return (o.min_scale + o.max_scale) / 2;
  return o.min_scale + (o.max_scale - o.min_scale) * static_cast<double>(layer) / (n - 1);
}

// The anchors' shapes (width, height) of one layer.
std::vector<std::pair<double, double>> Shapes(const SsdAnchorOptions& o, std::size_t layer) {
  std::vector<std::pair<double, double>> ratio_scale;  // (aspect ratio, scale)
  const double scale = ScaleOf(o, layer);
  if (layer == 0 && o.reduce_boxes_in_lowest_layer) {
    ratio_scale = {{1.0, 0.1}, {2.0, scale}, {0.5, scale}};
  } else {
    for (double r : o.aspect_ratios) ratio_scale.emplace_back(r, scale);
    if (o.interpolated_scale_aspect_ratio > 0) {
      const double next = layer + 1 == o.strides.size() ? 1.0 : ScaleOf(o, layer + 1);
      ratio_scale.emplace_back(o.interpolated_scale_aspect_ratio, std::sqrt(scale * next));
    }
  }
  std::vector<std::pair<double, double>> out;
  for (const auto& [ratio, s] : ratio_scale) {
    out.emplace_back(s * std::sqrt(ratio), s / std::sqrt(ratio));
  }
  return out;
}

double Sigmoid(double x) { return 1 / (1 + std::exp(-x)); }

}  // namespace

std::vector<SsdAnchor> SsdAnchors(const SsdAnchorOptions& o) {
  std::vector<SsdAnchor> out;
  for (std::size_t layer = 0; layer < o.strides.size(); ++layer) {
    const auto shapes = Shapes(o, layer);
    const int rows = (o.input_height + o.strides[layer] - 1) / o.strides[layer];
    const int cols = (o.input_width + o.strides[layer] - 1) / o.strides[layer];
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < cols; ++x)
        for (const auto& [w, h] : shapes) {
          out.push_back({static_cast<float>((x + 0.5) / cols), static_cast<float>((y + 0.5) / rows),
                         static_cast<float>(w), static_cast<float>(h)});
        }
  }
  return out;
}

std::vector<CategoryBox> DecodeSsd(const cv::Mat& boxes, const cv::Mat& scores,
                                   const std::vector<SsdAnchor>& anchors, cv::Size frame,
                                   const SsdDecodeOptions& o) {
  const int n = std::min<int>(boxes.size[1], static_cast<int>(anchors.size()));
  const int classes = scores.size[2];
  std::vector<CategoryBox> found;
  for (int i = 0; i < n; ++i) {
    const float* s = scores.ptr<float>(0, i);
    int best = -1;
    double p = 0;
    for (int c = 0; c < classes; ++c) {
      if (c == o.background) continue;
      if (const double q = Sigmoid(s[c]); q > p) p = q, best = c;
    }
    if (best < 0 || p < o.min_score) continue;
    const float* b = boxes.ptr<float>(0, i);
    const SsdAnchor& a = anchors[i];
    const double cy = b[0] / o.y_scale * a.h + a.y, cx = b[1] / o.x_scale * a.w + a.x;
    const double h = std::exp(b[2] / o.h_scale) * a.h, w = std::exp(b[3] / o.w_scale) * a.w;
    found.push_back({best,
                     p,
                     {(cx - w / 2) * frame.width, (cy - h / 2) * frame.height, w * frame.width,
                      h * frame.height}});
  }
  return SuppressOverlaps(std::move(found), o.nms_iou);
}

std::vector<CategoryBox> SuppressOverlaps(std::vector<CategoryBox> boxes, double nms_iou) {
  std::map<int, std::pair<std::vector<cv::Rect2d>, std::vector<float>>> by_class;
  for (const auto& b : boxes) {
    by_class[b.label].first.push_back(b.box);
    by_class[b.label].second.push_back(static_cast<float>(b.score));
  }
  std::vector<CategoryBox> out;
  for (const auto& [label, found] : by_class) {
    std::vector<int> keep;
    cv::dnn::NMSBoxes(found.first, found.second, 0.0F, static_cast<float>(nms_iou), keep);
    for (int k : keep) out.push_back({label, found.second[k], found.first[k]});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.score > b.score; });
  return out;
}

}  // namespace seekd::vision
