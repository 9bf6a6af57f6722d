#pragma once
// Plots drawn with OpenCV. Box plots as the paper's figures 2-4: one box per group (median,
// quartiles, whiskers to the furthest values within 1.5 IQR, outliers as dots); and line plots
// of series over 1, 2, ... n.

#include <string>
#include <vector>

namespace seekd::experiments {

struct BoxGroup {
  std::string label;
  std::vector<double> values;
};

struct BoxPlotOptions {
  std::string title;
  std::string y_label;  // with its unit, e.g. "search duration (s)"
  int width = 640;      // px
  int height = 480;     // px
};

// Writes a PNG to `path`. Returns an empty string on success, else what went wrong.
std::string DrawBoxPlot(const std::vector<BoxGroup>& groups, const BoxPlotOptions& options,
                        const std::string& path);

struct LineSeries {
  std::string label;
  std::vector<double> values;  // at x = 1, 2, ...
};

struct LinePlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  double marker_x = 0;  // > 0: a vertical line there (an event, e.g. a change)
  int width = 720;      // px
  int height = 480;     // px
};

// Writes a PNG to `path`; the y axis starts at 0. Empty on success, else what went wrong.
std::string DrawLinePlot(const std::vector<LineSeries>& series, const LinePlotOptions& options,
                         const std::string& path);

}  // namespace seekd::experiments
