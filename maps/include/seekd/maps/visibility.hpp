#pragma once
// What a robot's camera sees of a piece of furniture with several levels (a bookcase's shelves,
// a TV cabinet's, the cubby under a coffee table): from a viewpoint and a pitch, which part of
// each level is in view. A level is seen from above only, with the camera higher than it and
// far enough back to look down at it; a level under another is seen through the space between
// them (from low and close), and the level above hides the rest. A level's closed sides (a
// bookcase's back and ends) are walls up to the level above.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "seekd/core/pose.hpp"
#include "seekd/maps/costmap.hpp"
#include "seekd/maps/geojson.hpp"
#include "seekd/maps/polygon.hpp"

namespace seekd::maps {

// A robot's camera: its mount, the pitches its head can take (equal for a fixed camera), its
// fields of view and its range. Pitch is measured below the horizontal.
struct CameraModel {
  double mount_height_m = 1.0;
  double pitch_min_rad = 0.35;
  double pitch_max_rad = 0.35;
  double horizontal_fov_rad = 1.047;  // 60 degrees
  double vertical_fov_rad = 0.82;
  double range_m = 3.0;
  // A surface looked at more shallowly than this is not searched: what lies on it hides itself.
  double min_elevation_rad = 0.1;
};

// One surface of a piece of furniture.
struct Level {
  double height_m = 0;
  Polygon polygon;  // m, map frame
  // Per edge i (vertex i to i + 1): true when the camera can look in through it; empty: every
  // edge is open. A closed edge is a wall from this level up to the next one.
  std::vector<bool> open_edges;
};

// A piece's levels, the lowest first (heights increasing).
using LevelStack = std::vector<Level>;

// Whether walls (and other furniture) leave the floor plan's line from the eye to a point of the
// piece open; the geometry here knows only the piece itself.
using ClearSight = std::function<bool(const Eigen::Vector2d& eye, const Eigen::Vector2d& p)>;

// No obstacle cell of `costmap` on the segment from `eye` to `p` but the piece's own (within
// two cells of `piece`): a wall between a viewpoint in the next room and the piece hides it.
bool NothingBetween(const Costmap& costmap, const Polygon& piece, const Eigen::Vector2d& eye,
                    const Eigen::Vector2d& p);

// A location's levels: its own (each outline its own or the location's, its open sides as open
// edges), or one level at its height when it has none.
LevelStack LevelsOf(const LocationSpec& location);

// What a person calls level `index` of `count` (the lowest 0): "" for a single level, "top" for
// the highest, "lower shelf" under it when there are two, "bottom shelf" and "middle shelf"
// with three, "bottom shelf" and "shelf 2 from the bottom" ... with more.
std::string LevelName(std::size_t index, std::size_t count);

// "on the lower shelf of TV cabinet", "on top of bookcase", "on sofa" (no level word).
std::string OnLevel(const std::string& level_name, const std::string& location_name);

// The level nearest `height_m`.
std::size_t NearestLevel(const LevelStack& levels, double height_m);

// True when the camera at `viewpoint` (its yaw the camera's heading) tilted by `pitch_rad` sees
// the point `p` of level `index`: within range and both fields of view, looked down at by at
// least min_elevation_rad, and the sight line reaching it through an open side or from above,
// not through a level over it.
bool Sees(const CameraModel& camera, const Pose2D& viewpoint, double pitch_rad,
          const LevelStack& levels, std::size_t index, const Eigen::Vector2d& p);

// The share of level `index`'s area that the camera sees, over a grid of points `spacing_m`
// apart (its centroid for a level smaller than one cell).
double SeenShare(const CameraModel& camera, const Pose2D& viewpoint, double pitch_rad,
                 const LevelStack& levels, std::size_t index, double spacing_m = 0.02);

// How far back from the front of the piece (the nearest point of its levels along `heading`, a
// unit vector) the camera must stand, looking along `heading`, to see to the back of every level
// under another: through the gap between a level at h and the one over it at h', a camera at H
// above h' sees (h' - h) / (H - h') of its distance into the level. Each level's depth is its
// extent along `heading`; a level the camera is not above the next one of puts no bound, and
// none is farther than the camera's range allows (range_m less the level's depth). 0 when no
// level is under another.
double StandOffToSeeUnder(const CameraModel& camera, const LevelStack& levels,
                          const Eigen::Vector2d& heading);

struct Look {
  double pitch_rad = 0;
  double share = 0;  // of the level's area seen at that pitch
};

// The pitch within the camera's range (in steps of `pitch_step_rad`, both ends included) that
// sees the most of level `index`; the lowest such pitch on a tie.
Look BestLook(const CameraModel& camera, const Pose2D& viewpoint, const LevelStack& levels,
              std::size_t index, double pitch_step_rad = 0.02, double spacing_m = 0.02,
              const ClearSight& clear = {});

// What has been seen of a location's levels, look by look: a level's share is that of its
// points (a grid `spacing_m` apart) seen by any look so far.
class LevelCoverage {
 public:
  explicit LevelCoverage(LevelStack levels, double spacing_m = 0.02);
  // Marks what the camera sees from `viewpoint` at `pitch_rad` (where `clear`, when given, leaves
  // the line of sight open).
  void Look(const CameraModel& camera, const Pose2D& viewpoint, double pitch_rad,
            const ClearSight& clear = {});
  double SeenShare(std::size_t level) const;
  // The pitch (as BestLook steps them) that would see the most of level `level` not seen yet,
  // and that share of the level's area.
  maps::Look BestNewLook(const CameraModel& camera, const Pose2D& viewpoint, std::size_t level,
                         double pitch_step_rad = 0.05, const ClearSight& clear = {}) const;
  // True when every level's seen share reaches `threshold`.
  bool Covered(double threshold = 0.9) const;
  const LevelStack& levels() const { return levels_; }

 private:
  LevelStack levels_;
  std::vector<std::vector<Eigen::Vector2d>> points_;  // per level
  std::vector<std::vector<bool>> seen_;               // per level, per point
};

}  // namespace seekd::maps
