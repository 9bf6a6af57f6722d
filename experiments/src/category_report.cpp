// The category study's CSV and its Markdown report.
#include <algorithm>
#include <sstream>

#include <fmt/format.h>

#include "seekd/experiments/category_study.hpp"
#include "seekd/experiments/statistics.hpp"

namespace seekd::experiments {
namespace {

constexpr double kDefaultThreshold = 0.5;  // the detector's (SsdDecodeOptions::min_score)

std::vector<double> Thresholds() {
  std::vector<double> out;
  for (int i = 4; i <= 16; ++i) out.push_back(i * 0.05);
  return out;
}

int Positives(const std::vector<ImageOutcome>& outcomes) {
  return static_cast<int>(std::count_if(outcomes.begin(), outcomes.end(),
                                        [](const ImageOutcome& o) { return !o.image.negative; }));
}

// What the photo's detections at `threshold` are, in words: "person 0.63, dog 0.66".
std::string Seen(const ImageOutcome& o, double threshold) {
  std::string out;
  for (const auto& d : o.detections) {
    if (d.score < threshold) continue;
    out += fmt::format("{}{} {:.2f}", out.empty() ? "" : ", ", d.category, d.score);
  }
  return out.empty() ? "nothing" : out;
}

std::string Truth(const ImageOutcome& o) {
  std::string out;
  for (const auto& t : o.image.boxes) {
    if (!t.ignore) out += (out.empty() ? "" : ", ") + t.category;
  }
  return out;
}

void PerCategory(const std::vector<ImageOutcome>& outcomes, std::ostringstream& md) {
  md << "| category | boxes | found | false positives | precision | recall |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& [category, c] : CountAt(outcomes, kDefaultThreshold)) {
    if (c.tp + c.fn + c.fp == 0) continue;
    md << fmt::format("| {} | {} | {} | {} | {:.2f} | {:.2f} |\n", category, c.tp + c.fn, c.tp,
                      c.fp, c.Precision(), c.Recall());
  }
}

void Curve(const std::vector<ImageOutcome>& outcomes, std::ostringstream& md) {
  const int positives = std::max(1, Positives(outcomes));
  md << "| score threshold | recall | precision | false positives per negative photo | "
        "false positives per photo with objects |\n|---|---|---|---|---|\n";
  for (double t : Thresholds()) {
    const Counts all = CountAt(outcomes, t).at("all");
    md << fmt::format("| {:.2f} | {:.2f} | {:.2f} | {:.3f} | {:.2f} |\n", t, all.Recall(),
                      all.Precision(), FalsePositivesPerNegative(outcomes, t),
                      static_cast<double>(all.fp) / positives);
  }
}

}  // namespace

std::string CategoryStudyCsv(const std::vector<ImageOutcome>& outcomes) {
  std::ostringstream csv;
  csv << "threshold,category,tp,fp,fn,precision,recall,fp_per_negative\n";
  for (double t : Thresholds()) {
    const double fpn = FalsePositivesPerNegative(outcomes, t);
    for (const auto& [category, c] : CountAt(outcomes, t)) {
      csv << fmt::format("{:.2f},{},{},{},{},{:.4f},{:.4f},{:.4f}\n", t, category, c.tp, c.fp,
                         c.fn, c.Precision(), c.Recall(), fpn);
    }
  }
  return csv.str();
}

std::string CategoryStudyReport(const std::vector<ImageOutcome>& outcomes,
                                const std::vector<CurvePoint>& size_curve) {
  std::vector<double> latency;
  int boxes = 0, ignored = 0;
  for (const auto& o : outcomes) {
    latency.push_back(o.latency_ms);
    for (const auto& t : o.image.boxes) (t.ignore ? ignored : boxes) += 1;
  }
  const int positives = Positives(outcomes);
  std::ostringstream md;
  md << fmt::format("# The category detector on real photos\n\n{} photos with {} boxes written "
                    "down by looking (and {} regions that count neither way), {} photos with "
                    "none of the categories; a detection is right at IoU >= 0.5 with a box of "
                    "its category. Per photo, p50 {:.1f} ms (with OpenCV's own threads; "
                    "vision_bench measures one core).\n\n## At the detector's threshold, {:.2f}\n\n",
                    positives, boxes, ignored, static_cast<int>(outcomes.size()) - positives,
                    Quantile(latency, 0.5), kDefaultThreshold);
  PerCategory(outcomes, md);
  md << fmt::format("\nFalse positives per negative photo: {:.3f}.\n\n## Against the score "
                    "threshold\n\n", FalsePositivesPerNegative(outcomes, kDefaultThreshold));
  Curve(outcomes, md);
  md << fmt::format("\n## Each photo at {:.2f}\n\n| photo | holds | detected |\n|---|---|---|\n",
                    kDefaultThreshold);
  for (const auto& o : outcomes) {
    if (o.image.negative && Seen(o, kDefaultThreshold) == "nothing") continue;
    md << fmt::format("| {} | {} | {} |\n", o.image.file, o.image.negative ? "none" : Truth(o),
                      Seen(o, kDefaultThreshold));
  }
  md << "\n(Negative photos where nothing was detected are left out of this table.)\n";
  md << fmt::format("\n## Against the object's size\n\nEach true box's photo shrunk (scales 1 "
                    "to 0.09) onto a mid-grey frame of its size; detected at {:.2f} and IoU >= "
                    "0.5.\n\n| width share of the frame | boxes | detected |\n|---|---|---|\n",
                    kDefaultThreshold);
  for (const auto& p : size_curve) {
    md << fmt::format("| {:.3f} | {} | {:.2f} |\n", p.width_share, p.samples, p.probability);
  }
  return md.str();
}

}  // namespace seekd::experiments
