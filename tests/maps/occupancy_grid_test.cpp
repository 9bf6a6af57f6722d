#include "seekd/maps/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "test_support.hpp"

namespace seekd::maps {
namespace {

using seekd::testing::ReadFile;
using seekd::testing::ReferenceData;

constexpr const char* kYaml =
    "image: x.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\nnegate: 0\n"
    "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";

// A 3 x 2 PGM: top row black, white, grey(205); bottom row white, white, black.
std::string SmallPgm() {
  std::string pgm = "P5\n3 2\n255\n";
  for (int v : {0, 255, 205, 255, 255, 0}) pgm.push_back(static_cast<char>(v));
  return pgm;
}

TEST(OccupancyGridYamlTest, ReadsTheReferenceArena) {
  auto yaml = ParseMapYaml(ReadFile(ReferenceData("arena.yaml")));
  ASSERT_TRUE(yaml.ok()) << yaml.status().ToString();
  EXPECT_DOUBLE_EQ(yaml->resolution, 0.05);
  EXPECT_DOUBLE_EQ(yaml->occupied_thresh, 0.65);
  EXPECT_DOUBLE_EQ(yaml->free_thresh, 0.196);
  EXPECT_FALSE(yaml->negate);
  EXPECT_EQ(yaml->mode, MapMode::kTrinary);
}

TEST(OccupancyGridYamlTest, RejectsEachBadField) {
  struct Case {
    std::string yaml;
    std::string expected_message_part;
  };
  const std::vector<Case> cases = {
      {"origin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
       "missing field 'resolution'"},
      {"resolution: 0.05\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "missing field 'origin'"},
      {"resolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: 0.2\n",
       "missing field 'occupied_thresh'"},
      {"resolution: 0\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "positive"},
      {"resolution: -1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "positive"},
      {"resolution: .nan\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "finite"},
      {"resolution: abc\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
       "not a number"},
      {"resolution: 0.05\norigin: [0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
       "[x, y, yaw]"},
      {"resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 1.5\nfree_thresh: 0.2\n", "[0, 1]"},
      {"resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: -0.1\n", "[0, 1]"},
      {"resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.3\nfree_thresh: 0.3\n", "below"},
      {"resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\nmode: "
       "fancy\n",
       "unsupported mode"},
      {"[1, 2, 3]", "mapping"},
      {"resolution: [unclosed", "does not parse"},
      // Absurd values and shapes.
      {"resolution: 1e308\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
       "m per cell"},
      {"resolution: 1e-300\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
       "m per cell"},
      {"resolution: 0.05\norigin: [1e300, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
       "100 km"},
      {"resolution: 0.05\norigin: [0, 0, -1e9]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n",
       "100 rad"},
      {"resolution: 0.05\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
       "free_thresh: 0.2\n",
       "'resolution' appears twice"},
      {std::string(kYaml) + "# " + std::string(20000, 'x') + "\n", "a few lines"},
  };
  for (const auto& c : cases) {
    auto yaml = ParseMapYaml(c.yaml);
    ASSERT_FALSE(yaml.ok()) << c.yaml;
    EXPECT_EQ(yaml.status().code(), StatusCode::kInvalidArgument) << c.yaml;
    EXPECT_NE(yaml.status().message().find(c.expected_message_part), std::string::npos)
        << c.yaml << " -> " << yaml.status().message();
  }
}

TEST(OccupancyGridDecodeTest, TrinaryModeFollowsMapServer) {
  auto yaml = ParseMapYaml(kYaml);
  ASSERT_TRUE(yaml.ok());
  auto grid = DecodeMapImage(*yaml, SmallPgm());
  ASSERT_TRUE(grid.ok()) << grid.status().ToString();
  ASSERT_EQ(grid->width(), 3);
  ASSERT_EQ(grid->height(), 2);
  // Row 0 is the image's bottom row.
  EXPECT_EQ(grid->at(0, 0), kFree);
  EXPECT_EQ(grid->at(1, 0), kFree);
  EXPECT_EQ(grid->at(2, 0), kOccupied);
  EXPECT_EQ(grid->at(0, 1), kOccupied);
  EXPECT_EQ(grid->at(1, 1), kFree);
  // 205 -> occ = 50/255 = 0.196 -> not below free_thresh 0.196 -> unknown.
  EXPECT_EQ(grid->at(2, 1), kUnknown);
  const CellCounts counts = grid->Counts();
  EXPECT_EQ(counts.free, 3u);
  EXPECT_EQ(counts.occupied, 2u);
  EXPECT_EQ(counts.unknown, 1u);
}

TEST(OccupancyGridDecodeTest, NegateInvertsOccupancy) {
  auto yaml = ParseMapYaml(std::string(kYaml) + "");
  ASSERT_TRUE(yaml.ok());
  yaml->negate = true;
  auto grid = DecodeMapImage(*yaml, SmallPgm());
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->at(0, 0), kOccupied);  // white is occupied when negated
  EXPECT_EQ(grid->at(0, 1), kFree);
}

TEST(OccupancyGridDecodeTest, ScaleModeKeepsIntermediateValues) {
  auto yaml = ParseMapYaml(kYaml);
  ASSERT_TRUE(yaml.ok());
  yaml->mode = MapMode::kScale;
  std::string pgm = "P5\n1 1\n255\n";
  pgm.push_back(static_cast<char>(150));  // occ = 105/255 = 0.412
  auto grid = DecodeMapImage(*yaml, pgm);
  ASSERT_TRUE(grid.ok());
  // 1 + round(98 * (0.412 - 0.196) / (0.65 - 0.196)) = 1 + round(46.6) = 48.
  EXPECT_EQ(grid->at(0, 0), 48);
}

TEST(OccupancyGridDecodeTest, ReadsPngLikePgm) {
  auto yaml = ParseMapYaml(kYaml);
  ASSERT_TRUE(yaml.ok());
  cv::Mat image(2, 3, CV_8UC1);
  const int values[] = {0, 255, 205, 255, 255, 0};
  for (int i = 0; i < 6; ++i)
    image.at<std::uint8_t>(i / 3, i % 3) = static_cast<std::uint8_t>(values[i]);
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", image, png));
  auto from_png = DecodeMapImage(*yaml, std::string(png.begin(), png.end()));
  auto from_pgm = DecodeMapImage(*yaml, SmallPgm());
  ASSERT_TRUE(from_png.ok() && from_pgm.ok());
  EXPECT_EQ(from_png->cells(), from_pgm->cells());
}

TEST(OccupancyGridDecodeTest, RejectsBytesThatDoNotDecode) {
  auto yaml = ParseMapYaml(kYaml);
  ASSERT_TRUE(yaml.ok());
  auto grid = DecodeMapImage(*yaml, "this is not an image");
  ASSERT_FALSE(grid.ok());
  EXPECT_EQ(grid.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeMapImage(*yaml, "").status().code(), StatusCode::kInvalidArgument);
}

TEST(OccupancyGridDecodeTest, RejectsImagesOverTheLimitFromTheHeader) {
  auto yaml = ParseMapYaml(kYaml);
  ASSERT_TRUE(yaml.ok());
  ImportLimits limits;
  limits.max_width = 2;
  auto grid = DecodeMapImage(*yaml, SmallPgm(), limits);
  ASSERT_FALSE(grid.ok());
  EXPECT_EQ(grid.status().code(), StatusCode::kResourceExhausted);
  // A header that claims 100000 x 100000 is refused without decoding.
  auto huge = DecodeMapImage(*yaml, "P5\n100000 100000\n255\n\x01\x02");
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.status().code(), StatusCode::kResourceExhausted);
}

TEST(OccupancyGridDecodeTest, ImportsTheReferenceMaps) {
  for (const std::string name : {"arena", "hallway"}) {
    auto yaml = ParseMapYaml(ReadFile(ReferenceData(name + ".yaml")));
    ASSERT_TRUE(yaml.ok()) << name;
    auto grid = DecodeMapImage(*yaml, ReadFile(ReferenceData(name + ".pgm")));
    ASSERT_TRUE(grid.ok()) << name << ": " << grid.status().ToString();
    const CellCounts counts = grid->Counts();
    EXPECT_EQ(counts.free + counts.occupied + counts.unknown,
              static_cast<std::uint64_t>(grid->width()) * grid->height());
    EXPECT_GT(counts.free, counts.occupied) << name;
  }
  auto yaml = ParseMapYaml(ReadFile(ReferenceData("arena.yaml")));
  auto arena = DecodeMapImage(*yaml, ReadFile(ReferenceData("arena.pgm")));
  ASSERT_TRUE(arena.ok());
  EXPECT_EQ(arena->width(), 200);
  EXPECT_EQ(arena->height(), 160);
  // The arena is walled: its border cells are occupied.
  EXPECT_EQ(arena->at(0, 0), kOccupied);
  EXPECT_EQ(arena->at(199, 159), kOccupied);
  // The scenario's start (8.5, 6.5) lies in free space.
  const Eigen::Vector2d g = arena->info().WorldToGrid({8.5, 6.5});
  EXPECT_EQ(arena->at(static_cast<int>(g.x()), static_cast<int>(g.y())), kFree);
}

TEST(OccupancyGridInfoTest, WorldAndGridAgreeWithRotatedOrigin) {
  GridInfo info;
  info.resolution = 0.5;
  info.origin_x = 1;
  info.origin_y = 2;
  info.origin_yaw = M_PI / 2;
  info.width = 4;
  info.height = 4;
  // Cell (0, 0)'s centre is 0.25 m along the grid's x axis (the map's +y) and 0.25 m along its
  // y axis (the map's -x) from the origin.
  const Eigen::Vector2d c = info.CellCentre(0, 0);
  EXPECT_NEAR(c.x(), 0.75, 1e-12);
  EXPECT_NEAR(c.y(), 2.25, 1e-12);
  const Eigen::Vector2d g = info.WorldToGrid(c);
  EXPECT_NEAR(g.x(), 0.5, 1e-12);
  EXPECT_NEAR(g.y(), 0.5, 1e-12);
  EXPECT_TRUE(info.Contains(c));
  EXPECT_FALSE(info.Contains({2.0, 2.0}));
}

}  // namespace
}  // namespace seekd::maps
