// The camera detector with the category detector: a real photograph (darknet's dog.jpg) served
// as a robot's frame, its objects found by category, "my dog" told from any dog by its
// reference image, and frames that cannot be read failing the look with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "seekd/hw/vision.hpp"
#include "seekd/maps/polygon.hpp"
#include "seekd/vision/codec.hpp"

namespace seekd::hw {
namespace {

const std::filesystem::path kModels = SEEKD_MODELS_DIR;

Deadline Soon() { return std::chrono::steady_clock::now() + std::chrono::seconds(30); }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// Whatever frame the test sets.
class PhotoCamera final : public Camera {
 public:
  CameraFrame frame;
  Result<CameraFrame> Capture(Deadline) override { return frame; }
};

double IoU(const PixelBox& a, const cv::Rect2d& b) {
  const cv::Rect2d r(a.x, a.y, a.width, a.height);
  const double inter = (r & b).area();
  return inter / (r.area() + b.area() - inter);
}

class CategoryVisionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(kModels / vision::OidV4Detector().file)) return;
    auto d = vision::CategoryDetector::Load(kModels);
    ASSERT_TRUE(d.ok()) << d.status().ToString();
    model_ = std::shared_ptr<vision::CategoryDetector>(std::move(d).value());
  }
  static void TearDownTestSuite() { model_.reset(); }

  void SetUp() override {
    if (!model_) GTEST_SKIP() << "no model in " << kModels << ": run scripts/install-models.sh";
    cv::setNumThreads(0);  // see vision_detector_test.cpp: OpenCV's workers and TSan
    camera = std::make_shared<PhotoCamera>();
    CameraFrame& f = camera->frame;
    f.data = ReadFile(std::string(SEEKD_DATA_DIR) + "/images/categories/dog.jpg");
    f.media_type = "image/jpeg";
    f.width = 768, f.height = 576, f.fx = f.fy = 600, f.cx = 384, f.cy = 288;
    // 1 m up at the origin, looking along x and tilted down: the yard is a floor ahead.
    const vision::CameraPose pose = vision::MountedCamera(0, 0, 0, 1.0, 0.3);
    const Eigen::Quaterniond q(pose.rotation);
    f.z = 1.0, f.qx = q.x(), f.qy = q.y(), f.qz = q.z(), f.qw = q.w();
    categories = {{"rex", {"dog"}}, {"bike", {"bicycle"}}, {"cup", {"mug"}}};
  }

  VisionDetector Detector(bool with_images) {
    ModelSource images;
    if (with_images) {
      images = [this](const std::vector<std::string>& objects) {
        std::vector<std::shared_ptr<const vision::ObjectModel>> out;
        for (const auto& o : objects) {
          if (models.count(o)) out.push_back(models.at(o));
        }
        return Result<std::vector<std::shared_ptr<const vision::ObjectModel>>>(out);
      };
    }
    CategorySource source{model_, [this](const std::vector<std::string>& objects) {
                            std::map<std::string, std::vector<std::string>> out;
                            for (const auto& o : objects) {
                              if (categories.count(o)) out[o] = categories.at(o);
                            }
                            return Result<decltype(out)>(out);
                          }};
    return VisionDetector(camera, images, {{yard, 0.0}}, {}, source);
  }

  // A reference image of `object`: the part of dog.jpg inside `r`, or another photo.
  void Learn(const std::string& object, const cv::Mat& grey) {
    auto m = vision::Recogniser().Model(object, "img-" + object, grey);
    ASSERT_TRUE(m.ok()) << m.status().ToString();
    models[object] = std::make_shared<const vision::ObjectModel>(std::move(m).value());
  }
  cv::Mat Photo() {
    auto grey = vision::DecodeGrey(camera->frame.data, 1'000'000);
    return grey.ok() ? *grey : cv::Mat();
  }

  static std::shared_ptr<vision::CategoryDetector> model_;
  std::shared_ptr<PhotoCamera> camera;
  std::map<std::string, std::vector<std::string>> categories;
  std::map<std::string, std::shared_ptr<const vision::ObjectModel>> models;
  const maps::Polygon yard{{0.5, -6}, {12, -6}, {12, 6}, {0.5, 6}};
  // Written down by looking (tests/vision/ssd_test.cpp): x, y, width, height in px.
  const cv::Rect2d dog_box{132, 222, 176, 318};
  const cv::Rect2d bicycle_box{125, 135, 442, 285};
};
std::shared_ptr<vision::CategoryDetector> CategoryVisionTest::model_;

const Detection* Of(const std::vector<Detection>& seen, const std::string& object) {
  for (const auto& d : seen) {
    if (d.object == object) return &d;
  }
  return nullptr;
}

TEST_F(CategoryVisionTest, FindsObjectsByCategoryWithTheirBoxPlaceAndPhoto) {
  auto seen = Detector(false).Detect({"rex", "bike", "cup"}, 2.0, Soon());
  ASSERT_TRUE(seen.ok()) << seen.status().ToString();
  const Detection* rex = Of(*seen, "rex");
  const Detection* bike = Of(*seen, "bike");
  ASSERT_NE(rex, nullptr);
  ASSERT_NE(bike, nullptr);
  EXPECT_EQ(Of(*seen, "cup"), nullptr);  // no mug in the yard
  EXPECT_EQ(rex->category, "dog");
  EXPECT_EQ(bike->category, "bicycle");
  ASSERT_TRUE(rex->box && bike->box);
  EXPECT_GE(IoU(*rex->box, dog_box), 0.5);
  EXPECT_GE(IoU(*bike->box, bicycle_box), 0.5);
  EXPECT_GE(rex->confidence, 0.5);
  // Placed where the ray through the foot of the hand-drawn box, pixel (220, 540), meets the
  // floor: (1.19, 0.39) by the pinhole model worked by hand (left of the middle is +y).
  EXPECT_LT((rex->position - Eigen::Vector2d(1.19, 0.39)).norm(), 0.15)
      << rex->position.transpose();
  // The bicycle's wheels touch the floor at (346, 418) by hand: (1.76, 0.13). The detector's
  // box ends some 60 px lower (the dog in front of it), which puts the bicycle 0.3 m nearer:
  // a place is only as good as its box's foot.
  EXPECT_LT((bike->position - Eigen::Vector2d(1.76, 0.13)).norm(), 0.4)
      << bike->position.transpose();
  EXPECT_GT(bike->position.x(), rex->position.x() + 0.1);
  auto photo = vision::DecodeBgr(rex->snapshot_jpeg, 1'000'000);
  ASSERT_TRUE(photo.ok()) << photo.status().ToString();
  EXPECT_EQ(photo->cols, 480);
}

TEST_F(CategoryVisionTest, CombinedFindsMyDogNotAnyDog) {
  const cv::Mat grey = Photo();
  ASSERT_FALSE(grey.empty());
  Learn("rex", grey(cv::Rect(132, 222, 176, 318)).clone());
  Learn("tom", grey(cv::Rect(132, 222, 176, 318)).clone());  // the same look, another category
  categories["tom"] = {"cat"};
  auto other = vision::DecodeGrey(ReadFile(std::string(SEEKD_DATA_DIR) + "/images/objects/medicine.jpg"),
                                  4'000'000);
  ASSERT_TRUE(other.ok());
  Learn("fido", *other);  // a dog, but not this one
  categories["fido"] = {"dog"};
  auto seen = Detector(true).Detect({"rex", "tom", "fido", "bike"}, 2.0, Soon());
  ASSERT_TRUE(seen.ok()) << seen.status().ToString();
  const Detection* rex = Of(*seen, "rex");
  ASSERT_NE(rex, nullptr);
  EXPECT_EQ(rex->category, "dog");
  ASSERT_TRUE(rex->box);
  EXPECT_GE(IoU(*rex->box, dog_box), 0.5);  // the box is the detector's, the match confirms it
  EXPECT_EQ(Of(*seen, "tom"), nullptr) << "recognised, but no cat is in the frame";
  EXPECT_EQ(Of(*seen, "fido"), nullptr) << "a dog is in the frame, but not fido";
  EXPECT_NE(Of(*seen, "bike"), nullptr) << "no reference image: its category alone";
}

TEST_F(CategoryVisionTest, AFrameThatCannotBeReadFailsTheLookWithTheReason) {
  const CameraFrame good = camera->frame;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* what;
    std::function<void(CameraFrame&)> spoil;
    const char* reason;
  };
  const std::vector<Case> cases = {
      {"0 x 0", [](CameraFrame& f) { f.width = f.height = 0; }, "0 x 0 px"},
      {"30,000 x 30,000", [](CameraFrame& f) { f.width = f.height = 30000; }, "30000 x 30000"},
      {"NaN fx", [nan](CameraFrame& f) { f.fx = nan; }, "impossible intrinsics"},
      {"infinite cy", [](CameraFrame& f) { f.cy = INFINITY; }, "impossible intrinsics"},
      {"not an image", [](CameraFrame& f) { f.data = "hello"; }, "neither PNG nor JPEG"},
      {"a truncated JPEG header", [](CameraFrame& f) { f.data.resize(40); }, "JPEG"},
  };
  for (const Case& c : cases) {
    camera->frame = good;
    c.spoil(camera->frame);
    auto seen = Detector(false).Detect({"rex"}, 2.0, Soon());
    ASSERT_FALSE(seen.ok()) << c.what;
    EXPECT_NE(seen.status().message().find(c.reason), std::string::npos)
        << c.what << ": " << seen.status().message();
  }
  camera->frame = good;
  EXPECT_TRUE(Detector(false).Detect({"rex"}, 2.0, Soon()).ok());
}

}  // namespace
}  // namespace seekd::hw
