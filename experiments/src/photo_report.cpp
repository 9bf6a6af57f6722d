// The photo study's report and its rows.

#include <algorithm>
#include <sstream>

#include "seekd/experiments/detection_study.hpp"
#include "seekd/experiments/format.hpp"
#include "seekd/experiments/photo_study.hpp"
#include "seekd/experiments/statistics.hpp"

namespace seekd::experiments {

namespace {

std::string Row(const std::string& label, const PhotoRates& r) {
  return "| " + label + " | " + std::to_string(r.frames) + " | " + std::to_string(r.with_object) +
         " | " + Fixed(r.recall, 3) + " | " + Fixed(r.fp_per_frame, 3) + " | " +
         Fixed(100 * r.frames_with_fp, 1) + " % |\n";
}

const char* kHeader =
    "| frames | shown | with an object | recall | false reports per frame | frames with one |\n"
    "|---|---|---|---|---|---|\n";

std::string Table(const std::vector<PhotoFrame>& frames, double t) {
  std::ostringstream out;
  out << kHeader;
  for (const auto& c : kDetectionConditions) {
    out << Row(c, PhotoRatesAt(frames, t, [&](const PhotoFrame& f) { return f.condition == c; }));
  }
  out << Row("**all**", PhotoRatesAt(frames, t, [](const PhotoFrame&) { return true; }));
  const double bins[] = {50, 100, 160, 230};
  for (int b = 0; b < 3; ++b) {
    out << Row("object " + Fixed(bins[b], 0) + "-" + Fixed(bins[b + 1], 0) + " px (unoccluded)",
               PhotoRatesAt(frames, t, [&](const PhotoFrame& f) {
                 return f.condition != "occluded" &&
                        (f.shown.empty() || (f.width_px >= bins[b] && f.width_px < bins[b + 1]));
               }));
  }
  return out.str();
}

std::string PerObject(const std::vector<PhotoFrame>& frames, double t) {
  std::ostringstream out;
  std::vector<std::string> names;
  for (const auto& f : frames)
    if (!f.shown.empty() && std::find(names.begin(), names.end(), f.shown) == names.end())
      names.push_back(f.shown);
  std::sort(names.begin(), names.end());
  out << "| object | frames showing it | recall |\n|---|---|---|\n";
  for (const auto& n : names) {
    const auto r = PhotoRatesAt(frames, t, [&](const PhotoFrame& f) { return f.shown == n; });
    out << "| " << n << " | " << r.with_object << " | " << Fixed(r.recall, 3) << " |\n";
  }
  return out.str();
}

}  // namespace

std::string PhotoStudyReport(const PhotoStudy& study, const PhotoStudyOptions& options) {
  std::vector<PhotoFrame> tuning, reported;
  std::vector<double> ms;
  for (const auto& f : study.frames) {
    (f.tuning ? tuning : reported).push_back(f);
    ms.push_back(f.latency_ms);
  }
  const double t = study.threshold;
  const auto all = [](const PhotoFrame&) { return true; };
  std::ostringstream out;
  out << "# Photo study\n\n"
      << study.frames.size() << " frames (seed " << options.seed << "), "
      << vision::FeatureKindName(options.recogniser.features)
      << " features; every object looked for in every frame. Threshold chosen on the "
      << tuning.size() << " tuning frames (the highest keeping the best recall with at most "
      << Fixed(options.max_fp_per_frame, 3) << " false reports per frame): **" << Fixed(t, 2)
      << "**; tuning split at it: recall " << Fixed(PhotoRatesAt(tuning, t, all).recall, 3)
      << ", " << Fixed(PhotoRatesAt(tuning, t, all).fp_per_frame, 3)
      << " false reports per frame.\n\n"
      << "## The reported split (" << reported.size()
      << " frames, background photos the tuning split never shows) at " << Fixed(t, 2) << "\n\n"
      << Table(reported, t) << "\n" << PerObject(reported, t) << "\n"
      << "## The reported split at the service's default min_confidence 0.50\n\n"
      << Table(reported, 0.5) << "\n"
      << "Recognition time per frame (" << study.objects
      << " objects, one core): p50 " << Fixed(Quantile(ms, 0.5), 1) << " ms, p90 "
      << Fixed(Quantile(ms, 0.9), 1) << " ms.\n";
  return out.str();
}

std::string PhotoStudyCsv(const PhotoStudy& study) {
  std::ostringstream out;
  out << "frame,split,condition,background,shown,width_px,object,confidence,correct\n";
  for (size_t i = 0; i < study.frames.size(); ++i) {
    const auto& f = study.frames[i];
    const std::string head = std::to_string(i) + "," + (f.tuning ? "tuning" : "reported") + "," +
                             f.condition + "," + f.background + "," + f.shown + "," +
                             Fixed(f.width_px, 0) + ",";
    if (f.reports.empty()) out << head << ",0,0\n";
    for (const auto& r : f.reports)
      out << head << r.object << "," << Fixed(r.confidence, 4) << "," << (r.correct ? 1 : 0)
          << "\n";
  }
  return out.str();
}

}  // namespace seekd::experiments
