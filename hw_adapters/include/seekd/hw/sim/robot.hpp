#pragma once
// A simulated robot on an occupancy grid, on a virtual clock: unicycle kinematics with speed
// limits, navigation along planned paths on the inflated costmap, localisation drift and
// occasional loss (with a recovery behaviour that costs time and leaves an offset, the failure
// the paper reports), obstruction sensing, and a camera with a field of view and a range whose
// detector sees the scenario's ground truth with a miss and false-alarm rate. All noise is
// seeded; with noise off every outcome is exact.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "seekd/core/clock.hpp"
#include "seekd/hw/detector.hpp"
#include "seekd/hw/robot_adapter.hpp"
#include "seekd/maps/costmap.hpp"
#include "seekd/maps/path_distance.hpp"
#include "seekd/maps/polygon.hpp"
#include "seekd/maps/visibility.hpp"

namespace seekd::hw {

struct DetectionPoint {
  double width_share = 0;  // of the frame's width
  double probability = 0;
};

// P(detected) at `width_share` on `curve` (sorted by width_share, not empty).
double DetectionProbability(const std::vector<DetectionPoint>& curve, double width_share);

struct SimOptions {
  double max_linear_mps = 0.3;   // m/s
  double max_angular_rps = 0.8;  // rad/s
  double robot_radius_m = 0.25;  // m
  double sensor_range_m = 1.5;   // m, for approach and obstruction sensing
  double camera_fov_rad = 1.05;  // rad (60 degrees)
  double camera_range_m = 2.5;   // m
  double detect_time_s = 1.5;    // s a detection takes when an object is in view
  // The camera in 3D, for objects on furniture with levels: its height, the pitches its head
  // can take (equal: a fixed camera; a head rests at 0.35 rad within them), its vertical field
  // of view and how fast it tilts.
  double camera_height_m = 1.0;
  double camera_pitch_min_rad = 0.35;
  double camera_pitch_max_rad = 0.35;
  double camera_vertical_fov_rad = 0.82;
  double tilt_rps = 1.0;

  bool noise = false;               // off: exact, deterministic outcomes
  double drift_per_m = 0.02;        // m of localisation error (sd) per sqrt(m) driven
  double loss_per_m = 0.01;         // probability per metre of losing localisation
  double recovery_s = 8.0;          // s the recovery behaviour takes
  double recovery_offset_m = 0.25;  // m (sd) of the offset a recovery leaves
  // A localiser (AMCL) keeps the error bounded: each metre driven corrects this share of it
  // against the map (the error is multiplied by exp(-correction_per_m * metres)); 0 lets it
  // grow without bound.
  double correction_per_m = 0.3;
  // The share of the error left after a full turn in place, the sensors having seen the room.
  double relocalise_keep = 0.2;
  double detect_probability = 0.85;  // per look, per target in view
  double false_alarm_rate = 0.02;    // per look
  // A measured detector instead of detect_probability (with noise on): P(detected) against the
  // object's width over the frame's width at its distance (camera_fov_rad across), linear
  // between the points, the end points' beyond them; empty: detect_probability.
  std::vector<DetectionPoint> detection_curve;
  double object_width_m = 0.2;  // how wide the objects are, for detection_curve
  std::uint64_t seed = 1;

  // 0: as fast as possible. k > 0: actions also take 1/k of their simulated time in wall time,
  // so that a person can watch (10 = ten times faster than real time).
  double time_scale = 0;
};

// The camera model of the simulated robot's head (maps/visibility.hpp).
maps::CameraModel CameraModelOf(const SimOptions& options);

struct SimObject {
  std::string name;
  Eigen::Vector2d xy{0, 0};  // m
  // Its height above the floor: on furniture with levels, the level it lies on (the nearest
  // one), seen only where maps::Sees says; unset, it is seen over whatever it lies on.
  std::optional<double> height_m{};
};

// What the simulator knows of the world: the map, the furniture (objects on it are seen over
// it, walls block the view) and where the objects really are.
struct SimWorld {
  std::shared_ptr<const maps::OccupancyGrid> grid;
  std::vector<maps::Polygon> furniture;
  std::vector<SimObject> objects;
  // Per piece of furniture (in its order) its levels; a piece without (or past the end) is flat.
  std::vector<maps::LevelStack> levels{};
};

// Counters a run reports (for experiments and tests).
struct SimStats {
  double distance_m = 0;
  int localisation_losses = 0;
  int looks = 0;
};

class SimRobot;

// The detector that looks through a SimRobot's camera.
class SimDetector final : public Detector {
 public:
  explicit SimDetector(std::shared_ptr<SimRobot> robot) : robot_(std::move(robot)) {}
  Result<std::vector<Detection>> Detect(const std::vector<std::string>& targets, double budget_s,
                                        Deadline deadline) override;

 private:
  std::shared_ptr<SimRobot> robot_;
};

class SimRobot final : public RobotAdapter,
                       public Placeable,
                       public std::enable_shared_from_this<SimRobot> {
 public:
  SimRobot(SimWorld world, SimOptions options, Pose2D start, std::shared_ptr<VirtualClock> clock);

  Result<Pose2D> GetPose(Deadline deadline) override;
  Status NavigateTo(const Pose2D& goal, Deadline deadline, std::stop_token stop) override;
  Status Rotate(double angle_rad, Deadline deadline) override;
  Status DriveStraight(double distance_m, Deadline deadline) override;
  Status ApproachSurface(double distance_m, Deadline deadline) override;
  Result<bool> ObstructionAhead(double range_m, Deadline deadline) override;
  Status Stop() override;
  // Tilts the head within [camera_pitch_min_rad, camera_pitch_max_rad] at tilt_rps;
  // UNIMPLEMENTED for a fixed camera.
  Status TiltCamera(double pitch_rad, Deadline deadline) override;
  double pitch() const;
  // Unpaced (time_scale 0), a call is computation only: its guard may call it on the caller's
  // thread (hw::GuardCalls::kOnCallersThread).
  bool AnswersAtOnce() const { return options_.time_scale <= 0; }

  // Puts the robot at a pose (true and believed), e.g. before a new run.
  void Teleport(const Pose2D& pose);
  Placeable* placeable() override { return this; }
  Status PlaceAt(const Pose2D& pose, Deadline) override {
    Teleport(pose);
    return Status::Ok();
  }
  Pose2D true_pose() const;
  // What the camera sees now, for a simulated camera: the true pose (the scene is rendered from
  // it), the pose the robot believes it has (its frames are stamped with it, as a real robot's
  // are, so its detections carry the localisation error) and the objects within the camera's
  // range and field of view that no wall hides (nor, on furniture with levels, the camera's
  // 3D view); the head's height and pitch, and whether it tilts. Takes take_s of robot time.
  struct View {
    Pose2D pose;
    Pose2D believed;
    std::vector<SimObject> objects;
    double camera_height_m = 1.0;
    double pitch_rad = 0.35;
    bool tilts = false;
  };
  View Glimpse(double take_s);
  SimStats stats() const;
  const std::shared_ptr<VirtualClock>& clock() const { return clock_; }
  // Actions taken, e.g. "rotate -1.571", "drive 1.00", "approach 0.30", "detect", "navigate
  // 1.00 2.00", "obstructed", in order.
  std::vector<std::string> actions() const;

 private:
  friend class SimDetector;
  // Spends robot time. Unpaced (time_scale 0) the virtual clock advances at once; paced, a
  // Pacer spends it after the call has released the mutex, advancing the clock as the wall
  // time passes, so that GetPose and the clock answer during the action. An action's outcome
  // is decided when it starts; Stop() cuts its wall-time pause short, so that a cancel acts at
  // once: a navigation then ends where the robot is on its path, any other action at its end.
  void Spend(double dt_s);
  class Pacer {
   public:
    explicit Pacer(SimRobot& robot);
    ~Pacer();

   private:
    SimRobot& robot_;
    std::uint64_t stops_at_start_;
  };
  // A paced navigation under way: the believed poses along its path at robot times from its
  // start (rotations in place, then straight runs), and the robot time spent on it so far.
  struct Motion {
    std::vector<double> t_s;
    std::vector<Pose2D> poses;
    double spent_s = 0;
  };
  Pose2D MotionPose() const;  // under mutex_, with motion_ set
  // Under mutex_: the turns and runs from the current heading along `corners` to `goal`;
  // nullopt when `stop` is requested on the way.
  std::optional<Motion> MotionAlong(const std::vector<Eigen::Vector2d>& corners, const Pose2D& goal,
                                    std::stop_token stop) const;
  // Under mutex_: the localisation error after a drive of `length_m`; the seconds a loss of
  // localisation adds.
  double Drift(double length_m);
  Pose2D Believed() const;  // under mutex_: the true pose less the localisation error
  double Normal(double sd);
  bool FreeAt(const Eigen::Vector2d& p) const;
  std::optional<Eigen::Vector2d> NearestFree(const Eigen::Vector2d& p, double radius_m) const;
  // The first distance along the ray where the inflated costmap is blocked, up to range_m.
  double FreeRun(const Eigen::Vector2d& from, double yaw, double range_m) const;
  Result<std::vector<Detection>> Look(const std::vector<std::string>& targets, double budget_s);
  bool InView(const SimObject& object) const;               // under mutex_
  // Under mutex_, for an object with a height: whether the camera sees it on its level; nullopt
  // when it lies on no furniture with levels.
  std::optional<bool> SeenOnLevel(const SimObject& object) const;
  double DetectProbability(const SimObject& object) const;  // under mutex_, the object in view

  mutable std::mutex mutex_;
  SimWorld world_;
  SimOptions options_;
  std::shared_ptr<VirtualClock> clock_;
  maps::Costmap costmap_;  // inflated by the robot radius
  // Reused by every navigation (under mutex_), so a search costs what it visits, not the map.
  std::shared_ptr<maps::SearchWorkspace> workspace_;
  maps::Costmap obstacles_;  // not inflated, for surfaces and line of sight
  Pose2D true_pose_;
  double pitch_ = 0;              // the head's, rad below the horizontal
  Eigen::Vector2d offset_{0, 0};  // true position minus believed position, m
  std::mt19937_64 rng_;
  SimStats stats_;
  // The last kKeptActions only: a robot kept across thousands of searches would otherwise
  // grow by every action it ever took.
  static constexpr std::size_t kKeptActions = 4096;
  void Record(std::string action);  // under mutex_
  std::deque<std::string> actions_;
  double pending_s_ = 0;  // robot seconds the current call's Pacer spends (paced)
  std::optional<Motion> motion_;
  std::uint64_t stops_ = 0;  // Stop() calls so far; a Pacer ends its pause when it changes
  std::condition_variable stopped_;
};

}  // namespace seekd::hw
