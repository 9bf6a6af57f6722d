#include "seekd/vision/categories.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <opencv2/imgproc.hpp>

#include "seekd/vision/codec.hpp"
#include "seekd/vision/model_file.hpp"

namespace seekd::vision {
namespace {

TEST(CategoriesTest, WordsAreCheckedAndNameTheKnownOnes) {
  EXPECT_TRUE(ValidateCategories({}).ok());
  EXPECT_TRUE(ValidateCategories({"mug", "person"}).ok());
  const Status unknown = ValidateCategories({"mug", "Mug"});
  EXPECT_EQ(unknown.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(unknown.message().find("unknown category 'Mug' (known: mug, shoes, person, cat"),
            std::string::npos)
      << unknown.message();
  EXPECT_NE(ValidateCategories({"shoes", "shoes"}).message().find("named twice"),
            std::string::npos);
}

TEST(CategoriesTest, LabelsBelongToTheirCategory) {
  EXPECT_EQ(CategoryOfLabel("Coffee cup"), "mug");
  EXPECT_EQ(CategoryOfLabel("High heels"), "shoes");
  EXPECT_EQ(CategoryOfLabel("Cattle"), "");  // no household category
  EXPECT_TRUE(LabelIn("Boot", {"person", "shoes"}));
  EXPECT_FALSE(LabelIn("Boot", {"mug"}));
  EXPECT_FALSE(LabelIn("???", {"mug"}));
}

// Every label a category names is one the installed model has: a typo would find nothing.
TEST(CategoriesTest, EveryLabelIsInTheInstalledLabelMap) {
  const std::filesystem::path labels =
      std::filesystem::path(SEEKD_MODELS_DIR) / OidV4Detector().labels;
  if (!std::filesystem::exists(labels)) {
    GTEST_SKIP() << "no " << labels << ": run scripts/install-models.sh";
  }
  std::ifstream in(labels);
  std::set<std::string> known;
  for (std::string line; std::getline(in, line);) known.insert(line);
  for (const auto& c : KnownCategories()) {
    for (const auto& label : c.labels) {
      EXPECT_TRUE(known.count(std::string(label))) << c.name << ": " << label;
    }
  }
}

TEST(CategoriesCodecTest, DecodesColourAsBgrAndGreyAsThreeEqualChannels) {
  cv::Mat bgr(4, 6, CV_8UC3, cv::Scalar(200, 100, 20));  // blue-ish
  auto png = EncodePng(bgr);
  ASSERT_TRUE(png.ok());
  auto back = DecodeBgr(*png, 100);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->type(), CV_8UC3);
  EXPECT_EQ(back->at<cv::Vec3b>(2, 3), cv::Vec3b(200, 100, 20));
  auto jpeg = EncodeJpeg(bgr, 95);
  ASSERT_TRUE(jpeg.ok());
  back = DecodeBgr(*jpeg, 100);
  ASSERT_TRUE(back.ok());
  EXPECT_NEAR(back->at<cv::Vec3b>(2, 3)[0], 200, 6);
  EXPECT_NEAR(back->at<cv::Vec3b>(2, 3)[2], 20, 6);
  auto grey = EncodePng(cv::Mat(3, 3, CV_8U, cv::Scalar(77)));
  ASSERT_TRUE(grey.ok());
  back = DecodeBgr(*grey, 100);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->at<cv::Vec3b>(1, 1), cv::Vec3b(77, 77, 77));
  EXPECT_EQ(DecodeBgr(*png, 10).status().code(), StatusCode::kInvalidArgument);  // 24 pixels
}

}  // namespace
}  // namespace seekd::vision
