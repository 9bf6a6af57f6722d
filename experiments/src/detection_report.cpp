// The detection study's report and its curves.

#include <array>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "seekd/experiments/detection_study.hpp"
#include "seekd/experiments/format.hpp"
#include "seekd/experiments/statistics.hpp"

namespace seekd::experiments {

namespace {

bool NearAndUnoccluded(const DetectionCheck& c) {
  return c.condition != "occluded" && c.distance_m <= 2.0;
}

std::string Row(const std::string& label, const Rates& r) {
  return "| " + label + " | " + std::to_string(r.present) + " | " + std::to_string(r.absent) +
         " | " + Fixed(r.recall, 3) + " | " + Fixed(100 * r.false_positive, 2) + " % |\n";
}

}  // namespace

std::string DetectionStudyReport(const DetectionStudy& study,
                                 const DetectionStudyOptions& options) {
  const double t = ChooseThreshold(study.checks, 0.01);
  std::ostringstream out;
  out << "# Detection study\n\n"
      << study.latency_ms.size() << " generated 640x480 frames (seed " << options.seed << "), "
      << vision::FeatureKindName(options.recogniser.features) << " features (frame scaled by "
      << Fixed(options.recogniser.frame_scale, 2) << ", ratio " << Fixed(options.recogniser.ratio, 2)
      << "), pictures "
      << Fixed(options.object_width_m, 2)
      << " m wide at 0.5-2.5 m; 3 targets looked for in each frame.\n\n"
      << "Chosen confidence threshold: **" << Fixed(t, 2)
      << "** (the highest that keeps the best recall reachable with at most 1 % false "
         "positives over all checks).\n\n"
      << "| checks | target in view | target absent | recall | false positives |\n"
      << "|---|---|---|---|---|\n";
  for (const auto& c : kDetectionConditions) {
    out << Row(c, RatesAt(study.checks, t, [&](const DetectionCheck& k) { return k.condition == c; }));
  }
  out << Row("all", RatesAt(study.checks, t, [](const DetectionCheck&) { return true; }));
  out << Row("**unoccluded, within 2 m**", RatesAt(study.checks, t, NearAndUnoccluded));
  for (double lo = 0.5; lo < 2.5; lo += 0.5) {
    out << Row("distance " + Fixed(lo, 1) + "-" + Fixed(lo + 0.5, 1) + " m (unoccluded)",
               RatesAt(study.checks, t, [&](const DetectionCheck& k) {
                 return k.condition != "occluded" && k.distance_m >= lo && k.distance_m < lo + 0.5;
               }));
  }
  const auto& ms = study.latency_ms;
  out << "\nRecognition time per frame (3 targets, one core): p50 " << Fixed(Quantile(ms, 0.5), 1)
      << " ms, p90 " << Fixed(Quantile(ms, 0.9), 1) << " ms, max "
      << Fixed(Quantile(ms, 1.0), 1) << " ms.\n";
  return out.str();
}

std::string DrawDetectionCurves(const DetectionStudy& study, double chosen,
                                const std::string& path) {
  const int w = 900, h = 420, margin = 55, gap = 70;
  const int panel = (w - 2 * margin - gap) / 2;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const std::array<cv::Scalar, 5> colours{cv::Scalar(40, 40, 40), cv::Scalar(200, 90, 30),
                                          cv::Scalar(40, 150, 40), cv::Scalar(30, 140, 220),
                                          cv::Scalar(60, 40, 200)};
  const double fp_top = 0.05;  // the right panel's scale: false positives up to 5 %
  auto at = [&](int p, double x, double y) {
    return cv::Point(margin + p * (panel + gap) + static_cast<int>(x * panel),
                     h - margin - static_cast<int>(std::min(y, 1.0) * (h - 2 * margin)));
  };
  for (int p = 0; p < 2; ++p) {
    cv::rectangle(img, at(p, 0, 0), at(p, 1, 1), cv::Scalar(0, 0, 0), 1);
    for (int i = 0; i <= 4; ++i) {
      const double v = i / 4.0;
      cv::putText(img, Fixed(p == 0 ? v : v * fp_top * 100, p == 0 ? 2 : 1), at(p, 0, v) + cv::Point(-42, 4),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      cv::putText(img, Fixed(v, 2), at(p, v, 0) + cv::Point(-12, 18), cv::FONT_HERSHEY_SIMPLEX,
                  0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
    cv::line(img, at(p, chosen, 0), at(p, chosen, 1), cv::Scalar(160, 160, 160), 1);
    cv::putText(img, p == 0 ? "recall" : "false positives (%)", at(p, 0, 1) + cv::Point(0, -10),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, "confidence threshold", at(p, 0.3, 0) + cv::Point(0, 38),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  for (size_t c = 0; c < kDetectionConditions.size(); ++c) {
    std::vector<cv::Point> recall, fp;
    for (int i = 0; i <= 100; ++i) {
      const double t = i / 100.0;
      const Rates r = RatesAt(study.checks, t, [&](const DetectionCheck& k) {
        return k.condition == kDetectionConditions[c];
      });
      recall.push_back(at(0, t, r.recall));
      fp.push_back(at(1, t, r.false_positive / fp_top));
    }
    cv::polylines(img, recall, false, colours[c], 2, cv::LINE_AA);
    cv::polylines(img, fp, false, colours[c], 2, cv::LINE_AA);
    const cv::Point legend = at(0, 0.04, 0.42 - 0.075 * static_cast<double>(c));
    cv::line(img, legend, legend + cv::Point(20, 0), colours[c], 2, cv::LINE_AA);
    cv::putText(img, kDetectionConditions[c], legend + cv::Point(26, 4), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                colours[c], 1, cv::LINE_AA);
  }
  cv::putText(img, "chosen " + Fixed(chosen, 2), at(1, chosen, 1) + cv::Point(4, 16),
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(100, 100, 100), 1, cv::LINE_AA);
  if (!cv::imwrite(path, img)) return "cannot write " + path;
  return "";
}

}  // namespace seekd::experiments
