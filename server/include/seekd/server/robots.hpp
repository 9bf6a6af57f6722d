#pragma once
// The robots a server drives: declared in its configuration (id, adapter type, parameters) or
// handed in ready-made (tests). A simulated robot is placed on the map of the search it runs.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "seekd/core/clock.hpp"
#include "seekd/hw/detector.hpp"
#include "seekd/hw/remote.hpp"
#include "seekd/hw/robot_adapter.hpp"
#include "seekd/hw/sim/config.hpp"
#include "seekd/hw/sim/robot.hpp"
#include "seekd/search/search_run.hpp"
#include "seekd/storage/database.hpp"

namespace seekd::server {

// A robot of the configuration: the keys every kind takes, and each kind's own (adapter sim:
// hw::SimConfig's sim, start, objects and camera, read by the simulator; adapter remote:
// `remote`, read by the remote adapter).
struct RobotConfig : hw::SimConfig {
  std::string id;
  std::string adapter;         // its kind: "sim" or "remote" (robot_kinds.cpp registers them)
  hw::RemoteOptions remote;    // for adapter remote: the driver's address, TLS, session lease
  double call_timeout_s = 30;  // wall seconds allowed per adapter call, on top of its
                               // expected duration
  // "sim" (the simulator's seeded coin toss), "driver" (a remote driver's own detector),
  // "opencv" (recognition of the objects' reference images in camera frames: the simulator's
  // rendered camera, or a driver's CAPTURE), and for a driver's CAPTURE only "category" (the
  // objects' categories, by the category detector) or "combined" (both: hw::VisionDetector).
  std::string detector;
  double pose_updates_hz = 2;  // POSE events a second at most while the robot drives; 0: none
  // The robot's own pace, where the entry gives it, for its plans and its share of a search on
  // several (unset: the request's parameters). A simulated robot's speeds are its simulator's
  // max_linear_mps and max_angular_rps. Its detector's model is for the belief after its looks.
  search::OwnPace pace;
};

// Parses the `robots:` list of the configuration file. INVALID_ARGUMENT naming the robot and
// the field for an unknown adapter type, a duplicate id, a bad parameter, a key the adapter
// does not take, or a TLS file that cannot be read.
[[nodiscard]] Result<std::vector<RobotConfig>> ParseRobots(const YAML::Node& robots);

struct RobotStatus {
  std::string id;
  std::string adapter;
  std::string current_search;  // empty when idle
  std::optional<Pose2D> pose;
  std::string unavailable;  // why the adapter cannot be used now; empty when it can
};

// What a plan for a robot takes of it, without reserving it: its own pace (unset: the plan
// request's) and where it stands (a simulated robot not yet placed: its configured start, if
// any).
struct RobotPlanning {
  search::OwnPace pace;
  std::optional<Pose2D> pose;
};

class ObjectModels;
class KindRobot;
class StoredSupport;

class RobotRegistry {
 public:
  // `models`: the objects' reference images, for robots with detector opencv or combined;
  // `models_dir`: where the category detector's model is installed.
  RobotRegistry(storage::Database& db, ObjectModels& models,
                std::filesystem::path models_dir = "models");
  ~RobotRegistry();

  // FAILED_PRECONDITION when the robot's detector cannot find a target: it recognises objects
  // by their images and the target has none, or by category and the target has none (with
  // combined: neither). OK for an unknown robot (Acquire says NOT_FOUND).
  [[nodiscard]] Status CheckTargets(const std::string& robot_id,
                                    const std::vector<std::string>& targets);

  // INVALID_ARGUMENT for a duplicate id.
  [[nodiscard]] Status AddConfigured(const RobotConfig& config);
  [[nodiscard]] Status AddReady(const std::string& id, const std::string& adapter,
                                hw::RobotAdapter::Ptr robot, hw::Detector::Ptr detector,
                                Clock::Ptr clock, double call_timeout_s = 30,
                                double wall_per_robot_s = 1.5);

  // Reserves the robot for a search on `map_id` and gives its guarded parts (its kind builds
  // them for that map if needed: a simulated robot is placed on it). NOT_FOUND for an unknown
  // robot, FAILED_PRECONDITION when it is busy, UNAVAILABLE (with the reason) when its driver
  // is not connected.
  [[nodiscard]] Result<search::SearchRobot> Acquire(const std::string& robot_id,
                                                    const std::string& map_id,
                                                    const std::string& search_id);
  void Release(const std::string& robot_id);

  // What the simulator behind a robot has measured once placed on a map; nothing for a robot
  // without one.
  std::optional<hw::SimStats> StatsOf(const std::string& robot_id);

  std::vector<RobotStatus> List();
  // Each robot's id and the search it runs (empty when idle), without asking the adapters.
  std::vector<std::pair<std::string, std::string>> Assignments();
  [[nodiscard]] Result<RobotStatus> Get(const std::string& robot_id);
  // NOT_FOUND for an unknown robot.
  [[nodiscard]] Result<RobotPlanning> PlanningOf(const std::string& robot_id);

  // Told the wall time of each detection attempt of every robot acquired from now on (the
  // metrics' detector latency). Set before the first search.
  using DetectorObserver = std::function<void(const std::string& robot_id, double seconds)>;
  void SetDetectorObserver(DetectorObserver observer) { detector_observer_ = std::move(observer); }

 private:
  struct Entry {
    std::string adapter;
    std::string detector;              // sim, driver, opencv, category or combined
    std::unique_ptr<KindRobot> robot;  // built by its kind (or handed in ready-made)
    std::string busy_with;
  };
  RobotStatus StatusOf(const std::string& id, Entry& e);
  // INVALID_ARGUMENT when a robot has the id.
  [[nodiscard]] Status CheckFree(const std::string& id) const;
  Status CheckImages(const std::string& robot_id, const std::vector<std::string>& targets);

  storage::Database& db_;
  ObjectModels& models_;
  std::unique_ptr<StoredSupport> support_;  // what the kinds build their robots with
  DetectorObserver detector_observer_;
  std::mutex mutex_;
  std::map<std::string, Entry> robots_;
};

}  // namespace seekd::server
