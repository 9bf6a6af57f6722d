#include "seekd/maps/costmap.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace seekd::maps {

Costmap::Costmap(const OccupancyGrid& grid, const CostmapOptions& options) : info_(grid.info()) {
  const size_t n = static_cast<size_t>(width()) * height();
  obstacle_.assign(n, 0);
  free_.assign(n, 0);
  clearance_m_.assign(n, 0.0f);
  // distanceTransform measures the distance to the nearest zero pixel: obstacles are 0.
  cv::Mat open(height(), width(), CV_8UC1);
  for (int row = 0; row < height(); ++row) {
    auto* px = open.ptr<std::uint8_t>(row);
    for (int col = 0; col < width(); ++col) {
      const std::int8_t v = grid.at(col, row);
      const bool blocked = (v == kUnknown && options.unknown_is_blocked) ||
                           (v != kUnknown && v >= options.occupied_at_least);
      obstacle_[static_cast<size_t>(row) * width() + col] = blocked ? 1 : 0;
      px[col] = blocked ? 0 : 255;
    }
  }
  cv::Mat distance;
  cv::distanceTransform(open, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  for (int row = 0; row < height(); ++row) {
    const float* d = distance.ptr<float>(row);
    for (int col = 0; col < width(); ++col) {
      const size_t i = static_cast<size_t>(row) * width() + col;
      clearance_m_[i] = static_cast<float>(d[col] * info_.resolution);
      free_[i] = (obstacle_[i] == 0 && clearance_m_[i] >= options.robot_radius_m) ? 1 : 0;
    }
  }
  cv::Mat mask(height(), width(), CV_8UC1, free_.data());
  cv::Mat labels;
  cv::connectedComponents(mask, labels, 8, CV_32S);
  components_.assign(labels.begin<std::int32_t>(), labels.end<std::int32_t>());
  const size_t padded_width = static_cast<size_t>(width()) + 2;
  padded_free_.assign(padded_width * (height() + 2), 0);
  for (int row = 0; row < height(); ++row) {
    std::copy_n(free_.begin() + static_cast<long>(row) * width(), width(),
                padded_free_.begin() + static_cast<long>((row + 1) * padded_width + 1));
  }
}

std::optional<Cell> Costmap::CellAt(const Eigen::Vector2d& p_map) const {
  const Eigen::Vector2d g = info_.WorldToGrid(p_map);
  const Cell c{static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y()))};
  if (!InBounds(c)) return std::nullopt;
  return c;
}

}  // namespace seekd::maps
