#pragma once
// Box plots drawn with OpenCV, as the paper's figures 2-4: one box per group (median, quartiles,
// whiskers to the furthest values within 1.5 IQR, outliers as dots).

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

}  // namespace seekd::experiments
