#include "seekd/maps/visibility.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace seekd::maps {
namespace {

// Counter-clockwise from (x0, y0): edge 0 along y0, 1 along x1, 2 along y1, 3 along x0.
Polygon Box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

CameraModel Fixed(double pitch, double vertical_fov) {
  CameraModel c;
  c.mount_height_m = 1.0;
  c.pitch_min_rad = c.pitch_max_rad = pitch;
  c.horizontal_fov_rad = 1.6;
  c.vertical_fov_rad = vertical_fov;
  c.range_m = 3.0;
  c.min_elevation_rad = 0.1;
  return c;
}

// A strip of table top 0.75 m high, 1.5 to 2.5 m ahead of a camera 1 m up: it is searched where
// the camera looks down at it by 0.1 rad or more, i.e. up to 0.25 / tan(0.1) = 2.4916 m away.
TEST(VisibilityTest, ATableTopIsSeenWhereTheCameraLooksDownAtItSteeplyEnough) {
  const LevelStack table = {{0.75, Box(1.5, -0.01, 2.5, 0.01), {}}};
  CameraModel camera = Fixed(0.1, 1.0);
  EXPECT_NEAR(SeenShare(camera, {0, 0, 0}, 0.1, table, 0, 0.001), 0.9916, 0.002);
  // Steeper than the whole strip is seen from here (0.25 / tan(0.2) = 1.23 m): nothing.
  camera.min_elevation_rad = 0.2;
  EXPECT_EQ(SeenShare(camera, {0, 0, 0}, 0.1, table, 0, 0.001), 0.0);
  // Turned away from it: nothing.
  camera.min_elevation_rad = 0.1;
  EXPECT_EQ(SeenShare(camera, {0, 0, M_PI}, 0.1, table, 0, 0.001), 0.0);
}

TEST(VisibilityTest, ALevelAboveTheCameraIsNeverSeen) {
  const LevelStack shelf = {{1.8, Box(1.0, -0.4, 1.3, 0.4), {}}};
  CameraModel camera = Fixed(0, 1.0);
  camera.pitch_min_rad = -0.6;
  camera.pitch_max_rad = 1.0;
  EXPECT_EQ(BestLook(camera, {0, 0, 0}, shelf, 0).share, 0.0);
}

// From 1 to 1.6 m ahead the table's elevations span 0.152 to 0.245 rad. A camera fixed at 0.9
// rad with a 0.2 rad field sees none of it; a head that tilts from 0 to 0.9 sees all of it from
// 0.16 rad (the lowest step whose field spans both: 0.14 + 0.1 < 0.245).
TEST(VisibilityTest, AHeadThatTiltsFindsThePitchAFixedCameraMisses) {
  const LevelStack table = {{0.75, Box(1.0, -0.3, 1.6, 0.3), {}}};
  CameraModel camera = Fixed(0.9, 0.2);
  EXPECT_EQ(BestLook(camera, {0, 0, 0}, table, 0).share, 0.0);
  camera.pitch_min_rad = 0;
  const Look look = BestLook(camera, {0, 0, 0}, table, 0);
  EXPECT_NEAR(look.pitch_rad, 0.16, 1e-9);
  EXPECT_DOUBLE_EQ(look.share, 1.0);
}

// Shelves at 0.1 and 0.5 m, 0.3 m deep, the camera 0.3 m in front of them and 1 m up. The sight
// line to a point x of the low shelf meets the height 0.5 at 0.556 x + 0.311, over the upper
// shelf from x = 1.24 on: the upper shelf hides the back 0.06 m, 20 %, of the low one.
TEST(VisibilityTest, TheLevelAboveHidesTheBackOfTheOneUnderIt) {
  const Polygon strip = Box(1.0, -0.01, 1.3, 0.01);
  const LevelStack shelves = {{0.1, strip, {}}, {0.5, strip, {}}};
  const CameraModel camera = Fixed(1.1, 0.6);
  EXPECT_NEAR(SeenShare(camera, {0.7, 0, 0}, 1.1, shelves, 0, 0.001), 0.8, 0.005);
  EXPECT_FALSE(Sees(camera, {0.7, 0, 0}, 1.1, shelves, 0, {1.28, 0}));
  EXPECT_TRUE(Sees(camera, {0.7, 0, 0}, 1.1, shelves, 0, {1.2, 0}));
  const LevelStack low_only = {{0.1, strip, {}}};
  EXPECT_NEAR(SeenShare(camera, {0.7, 0, 0}, 1.1, low_only, 0, 0.001), 1.0, 1e-9);
}

// A bookcase open at its front (x = 1) only. From its end, the sight line to any point of the
// low shelf leaves through the end's wall (below 0.48 m, under the shelf at 0.5): nothing is
// seen; open all round, all of it; from the front, all of it despite its walls.
TEST(VisibilityTest, AClosedSideIsAWallUpToTheLevelAbove) {
  const Polygon outline = Box(1.0, -0.4, 1.3, 0.4);
  LevelStack bookcase = {{0.1, outline, {false, false, false, true}}, {0.5, outline, {}}};
  const CameraModel camera = Fixed(0.55, 0.6);
  const Pose2D at_its_end{1.15, -1.5, M_PI / 2};
  EXPECT_EQ(SeenShare(camera, at_its_end, 0.55, bookcase, 0), 0.0);
  CameraModel tilting = camera;
  tilting.pitch_min_rad = 0;
  tilting.pitch_max_rad = 1.2;
  EXPECT_DOUBLE_EQ(BestLook(tilting, {0.4, 0, 0}, bookcase, 0).share, 1.0);
  bookcase[0].open_edges.clear();
  EXPECT_DOUBLE_EQ(SeenShare(camera, at_its_end, 0.55, bookcase, 0), 1.0);
}

// The shelves of the case above, open front and back: 0.3 m in front the camera sees 80 % of
// the low one, 0.3 m behind the other 80 %; neither look alone reaches 90 %, both together see
// both shelves whole.
TEST(VisibilityTest, LooksFromTwoSidesTogetherCoverWhatNeitherCoversAlone) {
  LocationSpec cabinet;
  cabinet.polygon = Box(1.0, -0.01, 1.3, 0.01);
  cabinet.levels = {{0.1, {}, {1, 3}, {}}, {0.5, {}, {}, {}}};
  const LevelStack levels = LevelsOf(cabinet);
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_EQ(levels[0].open_edges, (std::vector<bool>{false, true, false, true}));
  EXPECT_EQ(levels[1].polygon, cabinet.polygon);

  const CameraModel camera = Fixed(1.1, 0.6);
  LevelCoverage low_shelf({levels[0], levels[1]}, 0.001);
  low_shelf.Look(camera, {0.7, 0, 0}, 1.1);
  EXPECT_NEAR(low_shelf.SeenShare(0), 0.8, 0.005);
  // The top shelf at 1.1 +- 0.3 rad: up to 0.5 / tan(0.8) = 0.486 m away, 62 % of it.
  EXPECT_NEAR(low_shelf.SeenShare(1), 0.619, 0.005);
  EXPECT_FALSE(low_shelf.Covered());
  low_shelf.Look(camera, {1.6, 0, M_PI}, 1.1);
  EXPECT_NEAR(low_shelf.SeenShare(0), 1.0, 1e-9);
  EXPECT_NEAR(low_shelf.SeenShare(1), 1.0, 1e-9);
  EXPECT_TRUE(low_shelf.Covered());

  // Without levels, one surface at the location's height and outline, open all round.
  cabinet.levels.clear();
  cabinet.height_m = 0.75;
  const LevelStack flat = LevelsOf(cabinet);
  ASSERT_EQ(flat.size(), 1u);
  EXPECT_DOUBLE_EQ(flat[0].height_m, 0.75);
  EXPECT_TRUE(flat[0].open_edges.empty());
}

// A bookcase 0.8 m wide and 0.3 m deep, open at the front (edge 0, y = 0), with a shelf at 0.1 m
// under its top at 0.7 m; the camera 1 m up, 2.5 m of range. From 2.4 m in front every point of
// the low shelf is at least sqrt(2.4^2 + 0.9^2) = 2.56 m from the eye, out of range: it is hidden
// from there, while the top (0.3 m below the eye) is partly in view. From 0.6 m in front the
// sight line from the shelf rises 0.9 m over 0.6 to 0.9 m and leaves through the open front
// (within 0.3 m) long before it climbs the 0.6 m to the top: the shelf is seen.
TEST(VisibilityTest, ABookcasesLowShelfIsHiddenFromAFarViewpointAndSeenFromClose) {
  const LevelStack bookcase = {{0.1, Box(0, 0, 0.8, 0.3), {true, false, false, false}},
                               {0.7, Box(0, 0, 0.8, 0.3), {}}};
  CameraModel camera = Fixed(0.3, 0.82);
  camera.pitch_min_rad = 0;
  camera.pitch_max_rad = 1.0;
  camera.range_m = 2.5;
  const Pose2D far{0.4, -2.4, M_PI / 2}, near{0.4, -0.6, M_PI / 2};
  EXPECT_DOUBLE_EQ(BestLook(camera, far, bookcase, 0).share, 0);
  EXPECT_GT(BestLook(camera, far, bookcase, 1).share, 0.2);
  const Look close = BestLook(camera, near, bookcase, 0);
  EXPECT_GT(close.share, 0.9);
  // Its points are 45 to 56 degrees down from there: the pitch that sees them is steep.
  EXPECT_GT(close.pitch_rad, 0.5);
}

// A unit 0.6 m deep (along x, the heading), shelves at 0.2 and 0.75 m, a camera 1.5 m up: through
// the 0.55 m gap under the upper shelf the camera sees 0.55 / 0.75 of its distance into the lower
// one, so it must stand 0.6 * 0.75 / 0.55 = 0.818 m from the front to see to the back.
TEST(VisibilityTest, TheStandOffToSeeUnderAShelfGrowsWithItsDepth) {
  CameraModel camera;
  camera.mount_height_m = 1.5;
  camera.range_m = 3.0;
  const Polygon unit = Box(2.0, -0.5, 2.6, 0.5);
  const LevelStack shelves = {{0.2, unit, {}}, {0.75, unit, {}}};
  const Eigen::Vector2d along_x(1, 0), along_y(0, 1);
  EXPECT_NEAR(StandOffToSeeUnder(camera, shelves, along_x), 0.6 * 0.75 / 0.55, 1e-9);
  // Seen from the side it is 1 m deep.
  EXPECT_NEAR(StandOffToSeeUnder(camera, shelves, along_y), 1.0 * 0.75 / 0.55, 1e-9);
  // No farther than the back stays in range.
  camera.range_m = 1.0;
  EXPECT_NEAR(StandOffToSeeUnder(camera, shelves, along_x), 0.4, 1e-9);
  // A camera under the upper shelf looks in below it from anywhere; a single level hides nothing.
  camera.range_m = 3.0;
  camera.mount_height_m = 0.7;
  EXPECT_DOUBLE_EQ(StandOffToSeeUnder(camera, shelves, along_x), 0);
  camera.mount_height_m = 1.5;
  EXPECT_DOUBLE_EQ(StandOffToSeeUnder(camera, {{0.75, unit, {}}}, along_x), 0);
}

TEST(VisibilityTest, LevelsHaveTheNamesAPersonUses) {
  EXPECT_EQ(LevelName(0, 1), "");
  EXPECT_EQ(LevelName(0, 2), "lower shelf");
  EXPECT_EQ(LevelName(1, 2), "top");
  EXPECT_EQ(LevelName(0, 3), "bottom shelf");
  EXPECT_EQ(LevelName(1, 3), "middle shelf");
  EXPECT_EQ(LevelName(2, 4), "shelf 3 from the bottom");
  EXPECT_EQ(OnLevel("lower shelf", "TV cabinet"), "on the lower shelf of TV cabinet");
  EXPECT_EQ(OnLevel("top", "bookcase"), "on top of bookcase");
  EXPECT_EQ(OnLevel("", "sofa"), "on sofa");
  const LevelStack levels = {{0.1, {}, {}}, {0.5, {}, {}}, {1.8, {}, {}}};
  EXPECT_EQ(NearestLevel(levels, 0.45), 1u);
  EXPECT_EQ(NearestLevel(levels, 3.0), 2u);
}

}  // namespace
}  // namespace seekd::maps
