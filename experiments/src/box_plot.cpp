#include "seekd/experiments/box_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "seekd/experiments/statistics.hpp"

namespace seekd::experiments {
namespace {

// A "nice" tick step for a range: 1, 2 or 5 times a power of ten, about five ticks.
double TickStep(double range) {
  if (range <= 0) return 1;
  const double raw = range / 5;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * p) return m * p;
  }
  return 10 * p;
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 100 || v == std::floor(v) ? "%.0f" : "%.2g", v);
  return buf;
}

// The y axis label, written upright beside the axis.
void DrawYLabel(cv::Mat& img, const std::string& text, int left, const cv::Scalar& ink) {
  if (text.empty()) return;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, nullptr);
  cv::Mat label(size.height + 8, size.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(label, text, {2, size.height + 2}, cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1,
              cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int y0 = std::max(0, (img.rows - rotated.rows) / 2);
  if (rotated.rows <= img.rows && rotated.cols + 4 <= left)
    rotated.copyTo(img(cv::Rect(4, y0, rotated.cols, rotated.rows)));
}

// Horizontal grid lines with their values, from `lo` to `hi` by `step`.
template <typename YOf>
void DrawYTicks(cv::Mat& img, double lo, double hi, double step, int left, int right, YOf y_of,
                const cv::Scalar& ink, const cv::Scalar& grid) {
  for (double v = lo; v <= hi + step / 2; v += step) {
    const int y = y_of(v);
    cv::line(img, {left, y}, {img.cols - right, y}, grid, 1);
    const std::string t = Number(v);
    const cv::Size size = cv::getTextSize(t, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, nullptr);
    cv::putText(img, t, {left - 8 - size.width, y + size.height / 2}, cv::FONT_HERSHEY_SIMPLEX,
                0.45, ink, 1, cv::LINE_AA);
  }
}

// One group's box at x = cx (half its width `half`): whiskers to the furthest values within
// 1.5 IQR, the box from q1 to q3, the median, the outliers, and n under the axis.
template <typename YOf>
void DrawBox(cv::Mat& img, const BoxGroup& g, int cx, int half, int label_y, YOf y_of) {
  const cv::Scalar box_fill(235, 206, 135), line(160, 90, 30);
  const Summary s = Summarise(g.values);
  const double fence_lo = s.q1 - 1.5 * s.iqr(), fence_hi = s.q3 + 1.5 * s.iqr();
  double whisker_lo = s.q1, whisker_hi = s.q3;
  for (double v : g.values) {
    if (v >= fence_lo) whisker_lo = std::min(whisker_lo, v);
    if (v <= fence_hi) whisker_hi = std::max(whisker_hi, v);
  }
  cv::line(img, {cx, y_of(whisker_lo)}, {cx, y_of(s.q1)}, line, 1, cv::LINE_AA);
  cv::line(img, {cx, y_of(s.q3)}, {cx, y_of(whisker_hi)}, line, 1, cv::LINE_AA);
  cv::line(img, {cx - half / 2, y_of(whisker_lo)}, {cx + half / 2, y_of(whisker_lo)}, line, 1);
  cv::line(img, {cx - half / 2, y_of(whisker_hi)}, {cx + half / 2, y_of(whisker_hi)}, line, 1);
  cv::rectangle(img, {cx - half, y_of(s.q3)}, {cx + half, y_of(s.q1)}, box_fill, cv::FILLED);
  cv::rectangle(img, {cx - half, y_of(s.q3)}, {cx + half, y_of(s.q1)}, line, 1);
  cv::line(img, {cx - half, y_of(s.median)}, {cx + half, y_of(s.median)}, cv::Scalar(30, 30, 200),
           2);
  for (double v : g.values) {
    if (v < fence_lo || v > fence_hi) cv::circle(img, {cx, y_of(v)}, 3, line, 1, cv::LINE_AA);
  }
  const std::string n = "n=" + std::to_string(s.n);
  const cv::Size ns = cv::getTextSize(n, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, nullptr);
  cv::putText(img, n, {cx - ns.width / 2, label_y}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(110, 110, 110), 1, cv::LINE_AA);
}

}  // namespace

std::string DrawBoxPlot(const std::vector<BoxGroup>& groups, const BoxPlotOptions& options,
                        const std::string& path) {
  if (groups.empty()) return "no groups to plot";
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& g : groups) {
    for (double v : g.values) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) return "no values to plot";
  if (hi - lo < 1e-9) {
    lo -= 1;
    hi += 1;
  }
  const double step = TickStep(hi - lo);
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;

  const int left = 80, right = 20, top = 50, bottom = 60;
  const int w = options.width, h = options.height;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  auto y_of = [&](double v) {
    return static_cast<int>(std::lround(top + (hi - v) / (hi - lo) * (h - top - bottom)));
  };
  // Axes, grid and ticks.
  DrawYTicks(img, lo, hi, step, left, right, y_of, ink, grid);
  cv::line(img, {left, top}, {left, h - bottom}, ink, 1);
  cv::line(img, {left, h - bottom}, {w - right, h - bottom}, ink, 1);
  // Boxes.
  const double slot = static_cast<double>(w - left - right) / groups.size();
  for (size_t i = 0; i < groups.size(); ++i) {
    const auto& g = groups[i];
    const int cx = static_cast<int>(left + slot * (i + 0.5));
    const int half = static_cast<int>(std::min(40.0, slot * 0.3));
    const cv::Size size = cv::getTextSize(g.label, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, nullptr);
    cv::putText(img, g.label, {cx - size.width / 2, h - bottom + 22}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                ink, 1, cv::LINE_AA);
    if (g.values.empty()) continue;
    DrawBox(img, g, cx, half, h - bottom + 40, y_of);
  }
  // Title and the y axis label (written upright beside the axis).
  cv::putText(img, options.title, {left, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, ink, 1, cv::LINE_AA);
  DrawYLabel(img, options.y_label, left, ink);
  if (!cv::imwrite(path, img)) return "cannot write '" + path + "'";
  return "";
}

std::string DrawLinePlot(const std::vector<LineSeries>& series, const LinePlotOptions& options,
                         const std::string& path) {
  double lo = 0, hi = -INFINITY;  // from zero: the reader compares heights
  std::size_t n = 0;
  for (const auto& l : series) {
    n = std::max(n, l.values.size());
    for (double v : l.values) hi = std::max(hi, v);
  }
  if (n < 2 || !std::isfinite(hi)) return "too few values to plot";
  const double step = TickStep(hi - lo);
  hi = std::ceil(hi / step) * step;
  const int left = 80, right = 20, top = 50, bottom = 70;
  const int w = options.width, h = options.height;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  auto y_of = [&](double v) {
    return static_cast<int>(std::lround(top + (hi - v) / (hi - lo) * (h - top - bottom)));
  };
  auto x_of = [&](double i) {  // i = 1..n
    return static_cast<int>(std::lround(left + (i - 1) / (n - 1) * (w - left - right)));
  };
  DrawYTicks(img, lo, hi, step, left, right, y_of, ink, grid);
  const double x_step = TickStep(static_cast<double>(n));
  for (double i = x_step; i <= n; i += x_step) {
    const std::string t = Number(i);
    cv::line(img, {x_of(i), h - bottom}, {x_of(i), h - bottom + 4}, ink, 1);
    const cv::Size size = cv::getTextSize(t, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, nullptr);
    cv::putText(img, t, {x_of(i) - size.width / 2, h - bottom + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                ink, 1, cv::LINE_AA);
  }
  if (options.marker_x > 0) {
    cv::line(img, {x_of(options.marker_x), top}, {x_of(options.marker_x), h - bottom},
             cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  }
  cv::line(img, {left, top}, {left, h - bottom}, ink, 1);
  cv::line(img, {left, h - bottom}, {w - right, h - bottom}, ink, 1);
  const std::vector<cv::Scalar> colours = {
      {40, 40, 200}, {180, 110, 30}, {40, 150, 40}, {130, 130, 130}, {160, 40, 160}};
  for (std::size_t k = 0; k < series.size(); ++k) {
    const cv::Scalar c = colours[k % colours.size()];
    const auto& v = series[k].values;
    for (std::size_t i = 1; i < v.size(); ++i) {
      cv::line(img, {x_of(static_cast<double>(i)), y_of(v[i - 1])},
               {x_of(static_cast<double>(i + 1)), y_of(v[i])}, c, 2, cv::LINE_AA);
    }
    const int ly = top + 8 + static_cast<int>(k) * 20;  // the legend, top right
    cv::line(img, {w - right - 190, ly}, {w - right - 165, ly}, c, 2, cv::LINE_AA);
    cv::putText(img, series[k].label, {w - right - 158, ly + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                ink, 1, cv::LINE_AA);
  }
  cv::putText(img, options.title, {left, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, ink, 1, cv::LINE_AA);
  const cv::Size xs = cv::getTextSize(options.x_label, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, nullptr);
  cv::putText(img, options.x_label, {left + (w - left - right - xs.width) / 2, h - 20},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1, cv::LINE_AA);
  DrawYLabel(img, options.y_label, left, ink);
  if (!cv::imwrite(path, img)) return "cannot write '" + path + "'";
  return "";
}

}  // namespace seekd::experiments
