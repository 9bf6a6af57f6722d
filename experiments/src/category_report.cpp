// The category study's CSV and its Markdown report.
#include <fmt/format.h>

#include <algorithm>
#include <sstream>

#include "seekd/experiments/category_study.hpp"
#include "seekd/experiments/statistics.hpp"

namespace seekd::experiments {
namespace {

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

void PerCategory(const std::vector<ImageOutcome>& outcomes, double threshold,
                 std::ostringstream& md) {
  md << "| category | boxes | found | false positives | precision | recall |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& [category, c] : CountAt(outcomes, threshold)) {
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

void EachPhoto(const std::vector<ImageOutcome>& outcomes, double threshold,
               std::ostringstream& md) {
  md << "| photo | holds | detected |\n|---|---|---|\n";
  for (const auto& o : outcomes) {
    if (o.image.negative && Seen(o, threshold) == "nothing") continue;
    md << fmt::format("| {} | {} | {} |\n", o.image.file, o.image.negative ? "none" : Truth(o),
                      Seen(o, threshold));
  }
  md << "\n(Negative photos where nothing was detected are left out of this table.)\n";
}

std::string Figures(const std::vector<ImageOutcome>& outcomes, double threshold) {
  const Counts all = CountAt(outcomes, threshold).at("all");
  return fmt::format("{:.2f} | {:.2f} | {:.3f}", all.Recall(), all.Precision(),
                     FalsePositivesPerNegative(outcomes, threshold));
}

double LatencyP50(const std::vector<ImageOutcome>& outcomes) {
  std::vector<double> latency;
  for (const auto& o : outcomes) latency.push_back(o.latency_ms);
  return Quantile(latency, 0.5);
}

void SummaryTable(const std::vector<StudyRun>& runs, std::ostringstream& md) {
  md << "| detector | threshold (chosen on tuning) | tuning: recall, precision, FP per negative "
        "| reported: recall | precision | FP per negative photo | p50 ms per photo |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& run : runs) {
    const auto tuning = Split(run.outcomes, false), reported = Split(run.outcomes, true);
    const double t = ChooseThreshold(tuning);
    std::string tuned = Figures(tuning, t);
    std::replace(tuned.begin(), tuned.end(), '|', ',');
    md << fmt::format("| {} | {:.2f} | {} | {} | {:.1f} |\n", run.name, t, tuned,
                      Figures(reported, t), LatencyP50(run.outcomes));
  }
}

void Run(const StudyRun& run, std::ostringstream& md) {
  const auto tuning = Split(run.outcomes, false), reported = Split(run.outcomes, true);
  const double t = ChooseThreshold(tuning);
  md << fmt::format("\n## {}\n\n### The tuning split against the threshold\n\n", run.name);
  Curve(tuning, md);
  md << fmt::format("\nChosen: {:.2f}.\n\n### The reported split at {:.2f}\n\n", t, t);
  PerCategory(reported, t, md);
  md << fmt::format("\nFalse positives per negative photo: {:.3f}.\n\n",
                    FalsePositivesPerNegative(reported, t));
  md << "### The reported split against the threshold (read only: nothing is chosen on it)\n\n";
  Curve(reported, md);
  md << fmt::format("\n### Each photo at {:.2f}\n\n", t);
  EachPhoto(run.outcomes, t, md);
}

}  // namespace

std::string CategoryStudyCsv(const std::vector<StudyRun>& runs) {
  std::ostringstream csv;
  csv << "detector,split,threshold,category,tp,fp,fn,precision,recall,fp_per_negative\n";
  for (const auto& run : runs) {
    for (const bool reported : {false, true}) {
      const auto outcomes = Split(run.outcomes, reported);
      for (double t : Thresholds()) {
        const double fpn = FalsePositivesPerNegative(outcomes, t);
        for (const auto& [category, c] : CountAt(outcomes, t)) {
          csv << fmt::format("{},{},{:.2f},{},{},{},{},{:.4f},{:.4f},{:.4f}\n", run.name,
                             reported ? "reported" : "tuning", t, category, c.tp, c.fp, c.fn,
                             c.Precision(), c.Recall(), fpn);
        }
      }
    }
  }
  return csv.str();
}

std::string CategoryStudyReport(const std::vector<StudyRun>& runs,
                                const std::vector<CurvePoint>& size_curve, double threshold) {
  const auto& outcomes = runs.front().outcomes;
  int photos[2] = {0, 0}, negatives[2] = {0, 0}, boxes[2] = {0, 0}, ignored = 0;
  for (const auto& o : outcomes) {
    (o.image.negative ? negatives : photos)[o.image.reported] += 1;
    for (const auto& t : o.image.boxes) t.ignore ? ++ignored : ++boxes[o.image.reported];
  }
  std::ostringstream md;
  md << fmt::format(
      "# The category detector on real photos\n\nThe tuning split: {} photos "
      "with {} boxes written down by looking and {} photos with none of the "
      "categories; the reported split: {} photos with {} boxes and {} without "
      "({} regions in all count neither way). A detection is right at IoU >= 0.5 "
      "with a box of its category. The threshold is chosen on the tuning split "
      "(ChooseThreshold) and the reported split is measured at it. Latency with "
      "OpenCV's own threads (vision_bench measures one core).\n\n",
      photos[0], boxes[0], negatives[0], photos[1], boxes[1], negatives[1], ignored);
  SummaryTable(runs, md);
  for (const auto& run : runs) Run(run, md);
  md << "\n## Against the object's size\n\nEach true box's photo (both splits) shrunk (scales 1 "
        "to 0.09) onto a mid-grey frame of its size, the whole frame at "
     << fmt::format("{:.2f}", threshold)
     << " and IoU >= 0.5.\n\n| width share of the frame | boxes | detected |\n|---|---|---|\n";
  for (const auto& p : size_curve) {
    md << fmt::format("| {:.3f} | {} | {:.2f} |\n", p.width_share, p.samples, p.probability);
  }
  return md.str();
}

}  // namespace seekd::experiments
