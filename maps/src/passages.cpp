#include "seekd/maps/passages.hpp"

#include <cmath>
#include <deque>
#include <opencv2/imgproc.hpp>

namespace seekd::maps {
namespace {

// The 8 neighbours of a cell.
constexpr int kDc[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDr[8] = {0, 1, 1, 1, 0, -1, -1, -1};

// How many separate places the cells `contact` (marked `mark` in `seen`) form, 8-connected.
int Groups(const Costmap& costmap, const std::vector<Cell>& contact, std::vector<int>& seen,
           int mark) {
  int groups = 0;
  for (const Cell& start : contact) {
    if (seen[costmap.Index(start)] != mark) continue;
    ++groups;
    std::deque<Cell> queue = {start};
    seen[costmap.Index(start)] = -mark;
    while (!queue.empty()) {
      const Cell c = queue.front();
      queue.pop_front();
      for (int k = 0; k < 8; ++k) {
        const Cell n{c.col + kDc[k], c.row + kDr[k]};
        if (!costmap.InBounds(n) || seen[costmap.Index(n)] != mark) continue;
        seen[costmap.Index(n)] = -mark;
        queue.push_back(n);
      }
    }
  }
  return groups;
}

}  // namespace

// Keeps the groups of narrow cells that open onto wide space in two places or more, numbered
// again from 1; the others' cells become 0.
void Passages::KeepThoroughfares(std::vector<std::int32_t>& narrow, int groups) {
  std::vector<std::vector<Cell>> contact(static_cast<size_t>(groups) + 1);
  std::vector<int> seen(narrow.size(), 0);
  for (size_t i = 0; i < narrow.size(); ++i) {
    if (narrow[i] == 0) continue;
    const Cell c = costmap_.CellOf(i);
    for (int k = 0; k < 8; ++k) {
      const Cell n{c.col + kDc[k], c.row + kDr[k]};
      if (!costmap_.IsFree(n) || narrow[costmap_.Index(n)] != 0) continue;
      if (seen[costmap_.Index(n)] == narrow[i]) continue;
      seen[costmap_.Index(n)] = narrow[i];
      contact[narrow[i]].push_back(n);
    }
  }
  std::vector<std::int32_t> renumbered(contact.size(), 0);
  for (int g = 1; g <= groups; ++g) {
    for (const Cell& c : contact[g]) seen[costmap_.Index(c)] = g;
    if (Groups(costmap_, contact[g], seen, g) >= 2) renumbered[g] = ++count_;
  }
  for (auto& label : narrow) label = renumbered[label];
}

Passages::Passages(const Costmap& costmap, double robot_radius_m) : costmap_(costmap) {
  const int w = costmap.width(), h = costmap.height();
  const double res = costmap.info().resolution;
  // Zero where two robots fit side by side (clearance of two radii); the distance transform
  // then says how far each cell is from such a place.
  cv::Mat apart(h, w, CV_8UC1);
  for (int row = 0; row < h; ++row) {
    auto* px = apart.ptr<std::uint8_t>(row);
    for (int col = 0; col < w; ++col) {
      const Cell c{col, row};
      px[col] = costmap.IsFree(c) && costmap.ClearanceM(c) >= 2 * robot_radius_m ? 0 : 255;
    }
  }
  cv::Mat distance;
  cv::distanceTransform(apart, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::Mat narrow(h, w, CV_8UC1, cv::Scalar(0));
  for (int row = 0; row < h; ++row) {
    const float* d = distance.ptr<float>(row);
    auto* px = narrow.ptr<std::uint8_t>(row);
    for (int col = 0; col < w; ++col) {
      // Half a cell of slack for the grid's steps.
      const bool wide = d[col] * res <= robot_radius_m + 0.5 * res;
      px[col] = costmap.IsFree({col, row}) && !wide ? 255 : 0;
    }
  }
  cv::Mat labels;
  const int groups = cv::connectedComponents(narrow, labels, 8, CV_32S) - 1;
  labels_.assign(labels.begin<std::int32_t>(), labels.end<std::int32_t>());
  KeepThoroughfares(labels_, groups);
}

std::int32_t Passages::At(const Cell& c) const {
  return costmap_.InBounds(c) ? labels_[costmap_.Index(c)] : 0;
}

std::set<std::int32_t> Passages::Along(const std::vector<Eigen::Vector2d>& route) const {
  std::set<std::int32_t> out;
  const double step = 0.5 * costmap_.info().resolution;
  const auto add = [&](const Eigen::Vector2d& p) {
    if (const auto cell = costmap_.CellAt(p); cell && At(*cell) != 0) out.insert(At(*cell));
  };
  for (size_t i = 0; i < route.size(); ++i) {
    add(route[i]);
    if (i + 1 == route.size()) break;
    const Eigen::Vector2d d = route[i + 1] - route[i];
    const int n = static_cast<int>(std::ceil(d.norm() / step));
    for (int k = 1; k < n; ++k) add(route[i] + d * (static_cast<double>(k) / n));
  }
  return out;
}

}  // namespace seekd::maps
