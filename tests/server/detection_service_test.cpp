// Reference images and the photos of detections through the real server: uploads are checked
// and bad ones change nothing; a search with `detector: opencv` on the simulator recognises the
// objects in rendered frames and keeps a photo of each, which GetDetectionImage returns.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "arena_robot.hpp"
#include "seekd/v1/search.grpc.pb.h"
#include "server_fixture.hpp"

namespace seekd {
namespace {

std::string Picture(const std::string& object) {
  std::ifstream in(std::string(SEEKD_DATA_DIR) + "/images/objects/" + object + ".jpg",
                   std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Png(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  cv::imencode(".png", image, bytes);
  return {bytes.begin(), bytes.end()};
}

struct DetectionServiceTest : testing::ServerTest {
  void SetUp() override {
    ServerTest::SetUp();
    search = v1::SearchService::NewStub(channel);
    ImportArena();  // its priors create the glasses, the keys and the other objects
  }
  void ConfigureOptions(server::ServerOptions& options) override {
    server::RobotConfig robot = seekd::testing::ArenaSimRobot();
    robot.detector = "opencv";
    options.robots = {robot};
  }
  grpc::Status Add(const std::string& object, const std::string& data, v1::ObjectImage* out) {
    v1::AddObjectImageRequest request;
    request.set_object(object);
    request.set_data(data);
    return objects->AddObjectImage(Ctx().get(), request, out);
  }
  int ImagesOf(const std::string& object) {
    v1::ListObjectImagesRequest request;
    request.set_object(object);
    v1::ListObjectImagesResponse response;
    EXPECT_TRUE(objects->ListObjectImages(Ctx().get(), request, &response).ok());
    return response.images_size();
  }
  // Searches for the targets (their photos uploaded) with the opencv detector; the events.
  std::vector<v1::SearchEvent> SearchFor(const std::vector<std::string>& targets) {
    v1::ObjectImage image;
    v1::StartSearchRequest request;
    for (const auto& t : targets) {
      EXPECT_TRUE(Add(t, Picture(t), &image).ok()) << t;
      request.add_targets(t);
    }
    request.set_map("arena");
    request.set_robot("sim-1");
    request.set_stop_when_found(true);
    v1::Search s;
    EXPECT_TRUE(search->StartSearch(Ctx().get(), request, &s).ok());
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(100));
    v1::WatchSearchRequest watch;
    watch.set_id(s.id());
    auto reader = search->WatchSearch(&ctx, watch);
    std::vector<v1::SearchEvent> events;
    for (v1::SearchEvent e; reader->Read(&e);) events.push_back(e);
    EXPECT_TRUE(reader->Finish().ok());
    return events;
  }
  // The photo of each accepted detection: the event's sequence and the detection.
  static std::map<std::string, std::pair<std::int64_t, v1::Detection>> PhotosOf(
      const std::vector<v1::SearchEvent>& events) {
    std::map<std::string, std::pair<std::int64_t, v1::Detection>> photos;
    for (const auto& e : events) {
      for (const auto& d : e.detections()) {
        if (d.accepted() && !d.photo_id().empty()) photos.emplace(d.object(), std::pair{e.sequence(), d});
      }
    }
    return photos;
  }
  std::unique_ptr<v1::SearchService::Stub> search;
};

TEST_F(DetectionServiceTest, AGoodPhotoIsStoredAndBadOnesChangeNothing) {
  v1::ObjectImage image;
  ASSERT_TRUE(Add("glasses", Picture("glasses"), &image).ok());
  EXPECT_EQ(image.object(), "glasses");
  EXPECT_EQ(image.media_type(), "image/jpeg");
  EXPECT_EQ(image.width(), 320);
  EXPECT_GT(image.features(), 100);

  std::string corrupt = Picture("glasses");
  corrupt.resize(600);
  const cv::Mat white(200, 200, CV_8U, cv::Scalar(255));
  std::string huge = Png(white);
  huge[16] = 0, huge[17] = 1, huge[18] = 0, huge[19] = 0;  // 65536 x 200 claimed
  huge[20] = 0, huge[21] = 1, huge[22] = 0, huge[23] = 0;  // 65536 x 65536
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"nothing", ""}, {"not an image", "GIF89a..."}, {"corrupt", corrupt},
      {"plain white", Png(white)}, {"huge", huge}, {"too many bytes", std::string(9 << 20, 'x')}};
  for (const auto& [what, data] : bad) {
    v1::ObjectImage out;
    const grpc::Status s = Add("glasses", data, &out);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << what << ": " << s.error_message();
    EXPECT_NE(s.error_message().find("reference image"), std::string::npos) << s.error_message();
  }
  v1::ObjectImage out;
  EXPECT_EQ(Add("spoon", Picture("glasses"), &out).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(ImagesOf("glasses"), 1);  // nothing else was stored

  v1::DeleteObjectImageRequest del;
  del.set_image_id(image.id());
  v1::DeleteObjectImageResponse deleted;
  EXPECT_TRUE(objects->DeleteObjectImage(Ctx().get(), del, &deleted).ok());
  EXPECT_EQ(objects->DeleteObjectImage(Ctx().get(), del, &deleted).error_code(),
            grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(ImagesOf("glasses"), 0);
}

TEST_F(DetectionServiceTest, ASearchForAnObjectWithoutAPhotoIsRefused) {
  v1::ObjectImage image;
  ASSERT_TRUE(Add("glasses", Picture("glasses"), &image).ok());
  v1::StartSearchRequest request;
  request.set_map("arena");
  request.add_targets("glasses");
  request.add_targets("keys");
  request.set_robot("sim-1");
  v1::Search s;
  const grpc::Status status = search->StartSearch(Ctx().get(), request, &s);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(status.error_message().find("seekctl object image add keys"), std::string::npos)
      << status.error_message();
  v1::ListSearchesRequest list;
  v1::ListSearchesResponse listed;
  ASSERT_TRUE(search->ListSearches(Ctx().get(), list, &listed).ok());
  EXPECT_EQ(listed.searches_size(), 0);
}

TEST_F(DetectionServiceTest, TheSearchRecognisesTheObjectsAndKeepsTheirPhotos) {
  const auto events = SearchFor({"glasses", "keys"});
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().state(), v1::SUCCEEDED) << events.back().message();
  const std::string search_id = events.back().search_id();
  auto photos = PhotosOf(events);
  ASSERT_EQ(photos.size(), 2u);
  // Placed on the furniture where they lie (side table, bar).
  EXPECT_LT(std::hypot(photos["glasses"].second.position().x() - 0.55,
                       photos["glasses"].second.position().y() - 3.65), 0.4);
  EXPECT_LT(std::hypot(photos["keys"].second.position().x() - 7.2,
                       photos["keys"].second.position().y() - 3.3), 0.4);

  v1::GetDetectionImageRequest get;
  get.set_search_id(search_id);
  get.set_sequence(photos["keys"].first);
  get.set_object("keys");
  v1::DetectionImage photo;
  ASSERT_TRUE(search->GetDetectionImage(Ctx().get(), get, &photo).ok());
  EXPECT_EQ(photo.object(), "keys");
  EXPECT_EQ(photo.media_type(), "image/jpeg");
  EXPECT_LE(photo.data().size(), 200'000u);
  const std::vector<unsigned char> bytes(photo.data().begin(), photo.data().end());
  EXPECT_FALSE(cv::imdecode(bytes, cv::IMREAD_COLOR).empty());

  get.set_sequence(1);  // the first event has no photo
  EXPECT_EQ(search->GetDetectionImage(Ctx().get(), get, &photo).error_code(),
            grpc::StatusCode::NOT_FOUND);
  get.set_sequence(100000);
  EXPECT_EQ(search->GetDetectionImage(Ctx().get(), get, &photo).error_code(),
            grpc::StatusCode::NOT_FOUND);
  get.set_sequence(0);
  EXPECT_EQ(search->GetDetectionImage(Ctx().get(), get, &photo).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
}

// Photos may show people: kept photo_retention_days (counted on the server's calendar), shown
// only to photo_role and above.
struct DetectionServicePhotoPolicyTest : DetectionServiceTest {
  void ConfigureOptions(server::ServerOptions& options) override {
    DetectionServiceTest::ConfigureOptions(options);
    options.calendar = calendar;
    options.photo_role = server::Role::kOperator;
    if (tokens.empty()) tokens = CreateRoleTokens(options);
  }
  grpc::Status Get(const v1::GetDetectionImageRequest& get, server::Role role) {
    auto ctx = Ctx();
    ctx->AddMetadata("authorization", "Bearer " + tokens.at(role));
    v1::DetectionImage photo;
    return search->GetDetectionImage(ctx.get(), get, &photo);
  }
  void Restart() {
    search.reset();
    StopServer();
    StartServer();
    search = v1::SearchService::NewStub(channel);
  }
  std::shared_ptr<VirtualClock> calendar = [] {
    auto c = std::make_shared<VirtualClock>();
    c->Advance(1.8e9);  // 2027
    return c;
  }();
  std::map<server::Role, std::string> tokens;
};

TEST_F(DetectionServicePhotoPolicyTest, PhotosAreShownToTheirRoleAndDeletedAfterTheRetention) {
  const auto events = SearchFor({"keys"});
  auto photos = PhotosOf(events);
  ASSERT_EQ(photos.count("keys"), 1u);
  v1::GetDetectionImageRequest get;
  get.set_search_id(events.back().search_id());
  get.set_sequence(photos["keys"].first);
  const grpc::Status viewer = Get(get, server::Role::kViewer);
  EXPECT_EQ(viewer.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_NE(viewer.error_message().find("needs operator"), std::string::npos)
      << viewer.error_message();
  EXPECT_TRUE(Get(get, server::Role::kOperator).ok());

  calendar->Advance(29 * 86400.0);  // younger than 30 days: kept across a restart
  Restart();
  EXPECT_TRUE(Get(get, server::Role::kAdmin).ok());
  calendar->Advance(2 * 86400.0);
  Restart();  // the sweep at start
  const grpc::Status gone = Get(get, server::Role::kAdmin);
  EXPECT_EQ(gone.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(gone.error_message().find("is no longer kept"), std::string::npos)
      << gone.error_message();
  // The search's story is unchanged: the event still names the photo it had.
  auto ctx = Ctx();
  v1::WatchSearchRequest watch;
  watch.set_id(events.back().search_id());
  auto reader = search->WatchSearch(ctx.get(), watch);
  std::vector<v1::SearchEvent> stored;
  for (v1::SearchEvent e; reader->Read(&e);) stored.push_back(e);
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_EQ(PhotosOf(stored)["keys"].second.photo_id(), photos["keys"].second.photo_id());
}

}  // namespace
}  // namespace seekd
