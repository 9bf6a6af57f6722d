#include "seekd/experiments/category_study.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

namespace seekd::experiments {
namespace {

namespace fs = std::filesystem;

const std::string kCategories = std::string(SEEKD_DATA_DIR) + "/images/categories";

TEST(CategoryStudyTest, LoadsEveryPhotoWithBoxesInsideItAndSources) {
  auto images = LoadCategoryStudy(kCategories);
  ASSERT_TRUE(images.ok()) << images.status().ToString();
  int positives[2] = {0, 0}, negatives[2] = {0, 0};
  for (const auto& i : *images) {
    SCOPED_TRACE(i.file);
    EXPECT_FALSE(i.source.empty());
    (i.negative ? negatives : positives)[i.reported] += 1;
    EXPECT_EQ(i.negative, i.boxes.empty());
    if (i.negative) {
      EXPECT_EQ(i.reported, i.file.starts_with("negatives/reported/"));
    }
  }
  EXPECT_EQ(positives[0], 11);  // tuning
  EXPECT_EQ(negatives[0], 28);
  EXPECT_EQ(positives[1], 8);  // reported
  EXPECT_EQ(negatives[1], 16);
}

TEST(CategoryStudyTest, AStudyFileWithABadBoxSaysWhichPhotoAndWhy) {
  const fs::path dir = fs::temp_directory_path() / "seekd-category-study-test";
  fs::create_directories(dir / "negatives" / "tuning");
  fs::create_directories(dir / "negatives" / "reported");
  cv::imwrite((dir / "p.jpg").string(), cv::Mat(100, 200, CV_8UC3, cv::Scalar(1, 2, 3)));
  auto write = [&](const std::string& boxes, const std::string& split = "tuning") {
    std::ofstream(dir / "study.json")
        << R"({"images": [{"file": "p.jpg", "source": "made here", "split": ")" << split
        << R"(", "boxes": [)" << boxes << "]}]}";
    return LoadCategoryStudy(dir.string());
  };
  EXPECT_TRUE(write(R"({"category": "mug", "box": [10, 10, 50, 50]})").ok());
  auto no_split = write(R"({"category": "mug", "box": [10, 10, 50, 50]})", "training");
  EXPECT_NE(no_split.status().message().find(
                "p.jpg: the split must be \"tuning\" or \"reported\""),
            std::string::npos)
      << no_split.status().message();
  auto outside = write(R"({"category": "mug", "box": [180, 10, 50, 50]})");
  EXPECT_NE(outside.status().message().find("p.jpg: the mug box [180, 10, 50, 50] is empty or "
                                            "outside the 200 x 100 photo"),
            std::string::npos)
      << outside.status().message();
  auto unknown = write(R"({"category": "spoon", "box": [10, 10, 50, 50]})");
  EXPECT_NE(unknown.status().message().find("unknown category 'spoon'"), std::string::npos);
  std::ofstream(dir / "study.json")
      << R"({"images": [{"file": "gone.jpg", "source": "x", "split": "tuning", "boxes": []}]})";
  EXPECT_NE(LoadCategoryStudy(dir.string()).status().message().find("gone.jpg: the photo cannot "
                                                                    "be read"),
            std::string::npos);
  ASSERT_TRUE(write(R"({"category": "mug", "box": [10, 10, 50, 50]})").ok());
  fs::remove_all(dir / "negatives" / "reported");
  EXPECT_NE(LoadCategoryStudy(dir.string()).status().message().find("negatives/reported"),
            std::string::npos);
  fs::remove_all(dir);
}

// One photo with two people (one small), a crowd that counts neither way, and a dog; the
// detections are made up so that each rule is exercised once.
TEST(CategoryStudyTest, CountsMatchesBestFirstIgnoresWhatCountsNeitherWayAndHonoursTheThreshold) {
  ImageOutcome o;
  o.image.boxes = {{"person", {0, 0, 100, 200}, false},
                   {"person", {300, 0, 20, 40}, false},
                   {"person", {400, 0, 200, 100}, true},
                   {"dog", {100, 150, 80, 50}, false}};
  o.detections = {{"person", 0.9, {5, 5, 95, 190}},     // matches the first person
                  {"person", 0.8, {0, 0, 100, 180}},    // the same person again: a false positive
                  {"person", 0.7, {450, 10, 60, 60}},   // inside the crowd: ignored
                  {"dog", 0.45, {100, 150, 80, 50}},    // right, but below 0.5
                  {"cat", 0.6, {100, 150, 80, 50}}};    // a dog taken for a cat
  ImageOutcome negative;
  negative.image.negative = true;
  negative.detections = {{"mug", 0.55, {0, 0, 10, 10}}, {"mug", 0.3, {0, 0, 10, 10}}};
  const std::vector<ImageOutcome> outcomes{o, negative};

  auto at = CountAt(outcomes, 0.5);
  EXPECT_EQ(at["person"].tp, 1);
  EXPECT_EQ(at["person"].fp, 1);
  EXPECT_EQ(at["person"].fn, 1);  // the small one
  EXPECT_EQ(at["dog"].fn, 1);
  EXPECT_EQ(at["cat"].fp, 1);
  EXPECT_EQ(at["mug"].fp, 0);  // negatives are counted on their own
  EXPECT_EQ(at["all"].tp, 1);
  EXPECT_EQ(at["all"].fp, 2);
  EXPECT_EQ(at["all"].fn, 2);
  EXPECT_EQ(CountAt(outcomes, 0.4)["dog"].tp, 1);
  EXPECT_DOUBLE_EQ(FalsePositivesPerNegative(outcomes, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(FalsePositivesPerNegative(outcomes, 0.25), 2.0);
}

// The threshold is read on the tuning split only: a reported photo that would favour another
// threshold changes nothing, and the rule (best recall at precision >= 0.8 and at most 0.05
// false positives per negative photo) picks the lowest threshold that keeps the negatives clean.
TEST(CategoryStudyTest, ChoosesTheThresholdOnTheTuningSplitAlone) {
  ImageOutcome person;
  person.image.boxes = {{"person", {0, 0, 100, 200}, false}};
  person.detections = {{"person", 0.42, {0, 0, 100, 200}}};
  ImageOutcome negative;
  negative.image.negative = true;
  negative.detections = {{"mug", 0.33, {0, 0, 10, 10}}};
  std::vector<ImageOutcome> tuning{person, negative};
  // 0.20-0.30: the negative's mug (1 per negative photo); 0.35-0.40: the person, clean; above,
  // nothing found: 0.40 is the highest of the best.
  EXPECT_DOUBLE_EQ(ChooseThreshold(tuning), 0.4);
  ImageOutcome reported = person;
  reported.image.reported = true;
  reported.detections = {{"person", 0.22, {0, 0, 100, 200}}};
  auto both = tuning;
  both.push_back(reported);
  EXPECT_DOUBLE_EQ(ChooseThreshold(Split(both, false)), 0.4);
  EXPECT_EQ(Split(both, true).size(), 1U);
  // Nothing qualifies (a false positive on the negative at every threshold): 0.5.
  negative.detections = {{"mug", 0.95, {0, 0, 10, 10}}};
  EXPECT_DOUBLE_EQ(ChooseThreshold({person, negative}), 0.5);
}

// The study on the shipped photos with the installed model: both dogs found where they are
// written down, at the detector's threshold, and nothing on the negatives there.
TEST(CategoryStudyTest, RunsOnTheShippedPhotos) {
  const fs::path models = SEEKD_MODELS_DIR;
  if (!fs::exists(models / vision::OidV4Detector().file)) {
    GTEST_SKIP() << "no model in " << models << ": run scripts/install-models.sh";
  }
  vision::SsdDecodeOptions decode;
  decode.min_score = 0.2;
  auto detector = vision::CategoryDetector::Load(models, vision::OidV4Detector(), decode);
  ASSERT_TRUE(detector.ok()) << detector.status().ToString();
  auto images = LoadCategoryStudy(kCategories);
  ASSERT_TRUE(images.ok());
  auto outcomes = RunCategoryStudy(*images, kCategories, **detector);
  ASSERT_TRUE(outcomes.ok()) << outcomes.status().ToString();
  auto at = CountAt(*outcomes, 0.5);
  EXPECT_EQ(at["dog"].tp, 3);
  EXPECT_EQ(at["dog"].fp, 0);
  EXPECT_EQ(FalsePositivesPerNegative(*outcomes, 0.5), 0.0);
  // Lower thresholds find more and wrongly more: the curve is monotone.
  EXPECT_GE(CountAt(*outcomes, 0.3)["all"].tp, at["all"].tp);
  EXPECT_GE(FalsePositivesPerNegative(*outcomes, 0.3), FalsePositivesPerNegative(*outcomes, 0.5));
  const std::string report = CategoryStudyReport({{"whole frame", 1, *outcomes}}, {}, 0.4);
  EXPECT_NE(report.find("| dog.jpg | dog, bicycle | dog 0.70, bicycle 0.69 |"), std::string::npos)
      << report;
  EXPECT_NE(report.find("the reported split: 8 photos"), std::string::npos) << report;
}

}  // namespace
}  // namespace seekd::experiments
