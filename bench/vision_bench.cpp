// Recognition time per 640x480 frame with 3 target objects, on one core: 16 rendered
// scenes (a table 0.8-2.0 m away, one target and one distractor picture on it, light blur and
// noise) looked at in turn, with p50/p90 as counters. Argument: 0 SIFT, 1 SIFT on a frame scaled
// by 0.75, 2 ORB, 3 AKAZE. Then the category detector (BM_CategoryDetect).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "seekd/vision/category_detector.hpp"
#include "seekd/vision/memory.hpp"
#include "seekd/vision/recogniser.hpp"
#include "seekd/vision/scene.hpp"

namespace seekd::vision {
namespace {

cv::Mat Picture(const std::string& path) {
  return cv::imread(std::string(SEEKD_DATA_DIR) + "/images/" + path, cv::IMREAD_GRAYSCALE);
}

std::vector<cv::Mat> Scenes() {
  const std::vector<std::string> targets{"glasses", "keys", "medicine"};
  std::vector<cv::Mat> out;
  std::mt19937_64 rng(7);
  for (int i = 0; i < 16; ++i) {
    const double d = 0.8 + 1.2 * i / 15.0, h = 0.6;
    const Surface table{{{d - 0.3, -1.5}, {d + 0.6, -1.5}, {d + 0.6, 1.5}, {d - 0.3, 1.5}}, h};
    std::vector<Card> cards{
        UprightCard(Picture("objects/" + targets[i % 3] + ".jpg"), {d, 0.15, h}, M_PI + 0.3, 0.22),
        UprightCard(Picture("distractors/home.jpg"), {d + 0.1, -0.25, h}, M_PI - 0.2, 0.22)};
    const double pitch = std::atan2(1.0 - (h + 0.1), d);
    out.push_back(Render({}, MountedCamera(0, 0, 0, 1.0, pitch), {table}, cards,
                         {.blur_sigma_px = 0.5, .noise_sd = 2}, rng));
  }
  return out;
}

void BM_Recognise(benchmark::State& state) {
  cv::setNumThreads(1);
  KeepFrameBuffers();
  RecogniserOptions options;
  if (state.range(0) == 1) options.frame_scale = 0.75;
  if (state.range(0) == 2) options.features = FeatureKind::kOrb;
  if (state.range(0) == 3) options.features = FeatureKind::kAkaze;
  if (options.features == FeatureKind::kOrb) options.reference_scales = {1.0, 0.5, 0.25};
  const Recogniser r(options);
  std::vector<ObjectModel> models;
  for (const char* name : {"glasses", "keys", "medicine"}) {
    models.push_back(*r.Model(name, name, Picture(std::string("objects/") + name + ".jpg")));
  }
  const std::vector<const ObjectModel*> looked_for{&models[0], &models[1], &models[2]};
  const std::vector<cv::Mat> scenes = Scenes();
  std::vector<double> ms;
  size_t i = 0, found = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    found += r.Find(scenes[i++ % scenes.size()], looked_for).size();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                     .count());
  }
  std::sort(ms.begin(), ms.end());
  state.counters["p50_ms"] = ms[ms.size() / 2];
  state.counters["p90_ms"] = ms[ms.size() * 9 / 10];
  state.counters["found_per_frame"] = static_cast<double>(found) / static_cast<double>(ms.size());
}
BENCHMARK(BM_Recognise)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Iterations(64)->Unit(benchmark::kMillisecond);

// The category detector on one core: darknet's dog.jpg (768 x 576, a dog, a bicycle, a car),
// preprocessing (resize to 300 x 300, RGB, scaling), the network and the decoding included.
// Counters: p50 and p90 per frame, and the process's peak resident memory (the model loaded).
void BM_CategoryDetect(benchmark::State& state) {
  cv::setNumThreads(1);
  auto detector = CategoryDetector::Load(SEEKD_MODELS_DIR);
  if (!detector.ok()) {
    state.SkipWithError(detector.status().ToString().c_str());
    return;
  }
  const cv::Mat photo = cv::imread(std::string(SEEKD_DATA_DIR) + "/images/categories/dog.jpg");
  std::vector<double> ms;
  std::size_t found = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    found += (*detector)->Detect(photo)->size();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                     .count());
  }
  std::sort(ms.begin(), ms.end());
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["p50_ms"] = ms[ms.size() / 2];
  state.counters["p90_ms"] = ms[ms.size() * 9 / 10];
  state.counters["found_per_frame"] = static_cast<double>(found) / static_cast<double>(ms.size());
  state.counters["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_CategoryDetect)->Iterations(64)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace seekd::vision

BENCHMARK_MAIN();
