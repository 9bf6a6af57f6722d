#include "seekd/experiments/photo_study.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <opencv2/imgproc.hpp>

namespace seekd::experiments {
namespace {

namespace fs = std::filesystem;

const std::string kImages = std::string(SEEKD_DATA_DIR) + "/images";

TEST(PhotoStudyTest, LoadsEachObjectWithItsOutlineInsideTheOtherPhoto) {
  auto objects = LoadPhotoObjects(kImages);
  ASSERT_TRUE(objects.ok()) << objects.status().ToString();
  ASSERT_EQ(objects->size(), 4u);
  for (const auto& o : *objects) {
    SCOPED_TRACE(o.name);
    ASSERT_EQ(o.outline.size(), 4u);
    EXPECT_GT(o.reference.cols, 100);
    // The outline's centre lies in the photo and the outline is a convex, clockwise quad of a
    // real size: no axis swapped, no corner order reversed.
    cv::Point2f c(0, 0);
    for (const auto& p : o.outline) c += p / 4.0f;
    EXPECT_TRUE(cv::Rect(0, 0, o.view.cols, o.view.rows).contains(c)) << c;
    EXPECT_TRUE(cv::isContourConvex(o.outline));
    EXPECT_GT(cv::contourArea(o.outline, true), 5000.0);  // positive: clockwise in image axes
  }
}

TEST(PhotoStudyTest, AViewsFileNamingAMissingPhotoSaysWhichAndWhere) {
  const fs::path dir = fs::temp_directory_path() / "seekd-photo-study-test";
  fs::create_directories(dir / "study");
  std::ofstream(dir / "study" / "views.json")
      << R"({"objects": [{"name": "mug", "reference": {"image": "mug.jpg"},
                         "view": {"image": "mug-2.jpg", "outline": [[0,0],[9,0],[9,9],[0,9]]}}]})";
  auto objects = LoadPhotoObjects(dir.string());
  ASSERT_FALSE(objects.ok());
  EXPECT_EQ(objects.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(objects.status().message().find("'mug'"), std::string::npos);
  EXPECT_NE(objects.status().message().find("mug.jpg"), std::string::npos);
  std::ofstream(dir / "study" / "views.json") << R"({"things": []})";
  EXPECT_FALSE(LoadPhotoObjects(dir.string()).ok());
  fs::remove_all(dir);
}

TEST(PhotoStudyTest, CountsFalseReportsPerFrameAndOnlyCorrectOnesAsFound) {
  std::vector<PhotoFrame> frames(4);
  frames[0].shown = "mug";
  frames[0].reports = {{"mug", 0.9, true}, {"book", 0.6, false}};
  frames[1].shown = "mug";
  frames[1].reports = {{"mug", 0.7, false}};  // the right object in the wrong place
  frames[2].reports = {{"book", 0.4, false}};
  auto all = [](const PhotoFrame&) { return true; };
  const PhotoRates at_half = PhotoRatesAt(frames, 0.5, all);
  EXPECT_EQ(at_half.frames, 4);
  EXPECT_EQ(at_half.with_object, 2);
  EXPECT_DOUBLE_EQ(at_half.recall, 0.5);
  EXPECT_DOUBLE_EQ(at_half.fp_per_frame, 2.0 / 4);
  EXPECT_DOUBLE_EQ(at_half.frames_with_fp, 2.0 / 4);
  const PhotoRates at_low = PhotoRatesAt(frames, 0.3, all);
  EXPECT_DOUBLE_EQ(at_low.fp_per_frame, 3.0 / 4);
  // The threshold that keeps the hit and costs no false report lies above 0.7.
  const double t = ChoosePhotoThreshold(frames, 0.0);
  EXPECT_GT(t, 0.7);
  EXPECT_LE(t, 0.9);
}

TEST(PhotoStudyTest, FindsPastedViewsWhereTheirOutlinesSayAndSplitsTheBackgrounds) {
  PhotoStudyOptions o;
  o.frames = 16;
  o.images_dir = kImages;
  o.object_share = 1.0;
  auto study = RunPhotoStudy(o);
  ASSERT_TRUE(study.ok()) << study.status().ToString();
  ASSERT_EQ(study->frames.size(), 16u);
  std::set<std::string> tuning, reported;
  int correct = 0;
  for (const auto& f : study->frames) {
    (f.tuning ? tuning : reported).insert(f.background);
    EXPECT_FALSE(f.shown.empty());
    EXPECT_GE(f.width_px, 50);
    EXPECT_LE(f.width_px, 220);
    for (const auto& r : f.reports) correct += r.correct ? 1 : 0;
  }
  for (const auto& b : tuning) EXPECT_EQ(reported.count(b), 0u) << b << " in both splits";
  // Were the pasted outline computed wrongly, no report could land inside it.
  EXPECT_GE(correct, 6);
}

}  // namespace
}  // namespace seekd::experiments
