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
#include "seekd/hw/sim.hpp"
#include "seekd/hw/sim_config.hpp"
#include "seekd/hw/vision.hpp"
#include "seekd/search/search_run.hpp"
#include "seekd/storage/database.hpp"

namespace seekd::server {

// A robot of the configuration: the keys every kind takes, and each kind's own (adapter sim:
// hw::SimConfig's sim, start, objects and camera, read by the simulator; adapter remote:
// `remote`, read by the remote adapter).
struct RobotConfig : hw::SimConfig {
  std::string id;
  std::string adapter;         // "sim" or "remote"
  hw::RemoteOptions remote;    // for adapter remote: the driver's address, TLS, session lease
  double call_timeout_s = 30;  // wall seconds allowed per adapter call, on top of its
                               // expected duration
  // "sim" (the simulator's seeded coin toss), "driver" (a remote driver's own detector),
  // "opencv" (recognition of the objects' reference images in camera frames: the simulator's
  // rendered camera, or a driver's CAPTURE), and for a driver's CAPTURE only "category" (the
  // objects' categories, by the category detector) or "combined" (both: hw::VisionDetector).
  std::string detector;
  double pose_updates_hz = 2;  // POSE events a second at most while the robot drives; 0: none
};

// Parses the `robots:` list of the configuration file. INVALID_ARGUMENT naming the robot and
// the field for an unknown adapter type, a duplicate id, a bad parameter, a key the adapter
// does not take, or a TLS file that cannot be read.
[[nodiscard]] Result<std::vector<RobotConfig>> ParseRobots(const YAML::Node& robots);

// A robot ready to run a search: guarded adapters and the clock its time is measured on (the
// search's part), and for a simulated robot the simulator behind them (its statistics).
struct ActiveRobot : search::SearchRobot {
  std::shared_ptr<hw::SimRobot> sim;
};

struct RobotStatus {
  std::string id;
  std::string adapter;
  std::string current_search;  // empty when idle
  std::optional<Pose2D> pose;
  std::string unavailable;  // why the adapter cannot be used now; empty when it can
};

class ObjectModels;

class RobotRegistry {
 public:
  // `models`: the objects' reference images, for robots with detector opencv or combined;
  // `models_dir`: where the category detector's model is installed.
  RobotRegistry(storage::Database& db, ObjectModels& models,
                std::filesystem::path models_dir = "models")
      : db_(db), models_(models), models_dir_(std::move(models_dir)) {}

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

  // Reserves the robot for a search on `map_id` (building a simulated robot for that map if
  // needed). NOT_FOUND for an unknown robot, FAILED_PRECONDITION when it is busy, UNAVAILABLE
  // (with the reason) when its driver is not connected.
  [[nodiscard]] Result<ActiveRobot> Acquire(const std::string& robot_id, const std::string& map_id,
                                            const std::string& search_id);
  void Release(const std::string& robot_id);

  // The simulator behind a configured robot once placed on a map (for its counters); null
  // otherwise.
  std::shared_ptr<hw::SimRobot> SimOf(const std::string& robot_id);

  std::vector<RobotStatus> List();
  [[nodiscard]] Result<RobotStatus> Get(const std::string& robot_id);

 private:
  struct Entry {
    std::string adapter;
    std::string detector;                     // sim, driver, opencv, category or combined
    std::optional<RobotConfig> config;        // for configured simulated robots
    std::shared_ptr<hw::RemoteRobot> remote;  // for remote robots
    ActiveRobot active;                       // built (for sim: on active_map)
    std::string active_map;
    std::string busy_with;
  };
  RobotStatus StatusOf(const std::string& id, Entry& e);
  // Puts a configured simulated robot on the map, with its detector.
  [[nodiscard]] Status PlaceSim(Entry& e, const std::string& robot_id, const std::string& map_id);
  // The image-based detector of `kind` (opencv, category, combined) on `camera`, placing what
  // it sees on `furniture`. FAILED_PRECONDITION when it needs the category model and that
  // cannot be loaded.
  Result<hw::Detector::Ptr> VisionDetector(const std::string& kind, hw::Camera::Ptr camera,
                                           std::vector<vision::Surface> furniture);
  // The category detector, loaded at the first call; the load's error on every call after a
  // failed one (a restart after installing the model retries). Called with mutex_ held.
  const Result<std::shared_ptr<vision::CategoryDetector>>& CategoryModel();
  Status CheckImages(const std::string& robot_id, const std::vector<std::string>& targets);

  storage::Database& db_;
  ObjectModels& models_;
  std::filesystem::path models_dir_;
  std::optional<Result<std::shared_ptr<vision::CategoryDetector>>> category_model_;
  std::mutex mutex_;
  std::map<std::string, Entry> robots_;
};

}  // namespace seekd::server
