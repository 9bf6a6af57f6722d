#pragma once
// The kinds of robot a configuration entry names (`adapter:`). Each kind reads its own keys and
// builds its robots; the registry keeps them without knowing which kind they are. A kind is
// registered in the table of robot_kinds.cpp.

#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/hw/camera.hpp"
#include "seekd/hw/detector.hpp"
#include "seekd/hw/sim/camera.hpp"
#include "seekd/hw/sim/robot.hpp"
#include "seekd/hw/vision.hpp"
#include "seekd/maps/occupancy_grid.hpp"
#include "seekd/maps/visibility.hpp"
#include "seekd/search/search_run.hpp"
#include "seekd/server/robots.hpp"

namespace seekd::server {

// A map's furniture, as the simulator and a camera need it.
struct Furniture {
  std::vector<maps::Polygon> pieces;     // each piece's outline
  std::vector<maps::LevelStack> levels;  // per piece, in order; empty for a flat piece
  // What a camera sees: a surface per flat piece's top and per level of a piece with levels
  // (the highest first), on which image detectors place their sightings.
  std::vector<vision::Surface> surfaces;
};

// What a kind builds its robots with: the stored maps, their furniture, the objects' pictures
// and seekd's image-based detectors.
class KindSupport {
 public:
  virtual ~KindSupport() = default;
  [[nodiscard]] virtual Result<maps::OccupancyGrid> Grid(const std::string& map_id) = 0;
  // The map's furniture (read once).
  [[nodiscard]] virtual Result<Furniture> FurnitureOf(const std::string& map_id) = 0;
  // The objects' reference pictures, as a simulated camera draws them.
  virtual hw::SimCamera::PictureSource Pictures() = 0;
  // The image-based detector `detector` (opencv, category, combined) on `camera`, placing what
  // it sees on `furniture`. FAILED_PRECONDITION when it needs the category model and that
  // cannot be loaded.
  [[nodiscard]] virtual Result<hw::Detector::Ptr> VisionDetector(
      const std::string& detector, hw::Camera::Ptr camera,
      std::vector<vision::Surface> furniture) = 0;
};

// A configured robot as its kind keeps it between searches.
class KindRobot {
 public:
  virtual ~KindRobot() = default;
  // Why it cannot be used now (its driver is not connected); OK when it can.
  [[nodiscard]] virtual Status Health() { return Status::Ok(); }
  // Its guarded parts for a search on `map_id`, built again when the map is not the last
  // search's. UNAVAILABLE (with the reason) when it cannot be used now.
  [[nodiscard]] virtual Result<search::SearchRobot> ForMap(const std::string& map_id,
                                                           KindSupport& support) = 0;
  // Its guarded robot now (for its pose); null before a simulated robot is first placed.
  virtual hw::RobotAdapter::Ptr Robot() = 0;
  // Its parts as last built: their pace is known before any map.
  virtual const search::SearchRobot& Parts() const = 0;
  // Where it will stand on a map it is not on yet (a simulated robot's configured start).
  virtual std::optional<Pose2D> Start() const { return std::nullopt; }
  // What the simulator behind it has measured; nothing for a robot without one.
  virtual std::optional<hw::SimStats> Stats() const { return std::nullopt; }
};

struct RobotKind {
  std::string_view name;
  std::string_view own_detector;  // the detector it has of its own
  std::string_view detectors;     // the detectors it takes, as an error message lists them
  bool real_camera;               // its frames show real objects: the category detector reads them
  // One of its own keys into `config`; `known` is false for a key it does not take.
  Status (*parse_key)(const std::string& key, const YAML::Node& value, const std::string& field,
                      RobotConfig& config, bool& known);
  // What its keys must satisfy together, once all are read.
  Status (*check)(const YAML::Node& entry, const RobotConfig& config);
  std::unique_ptr<KindRobot> (*build)(const RobotConfig& config);
};

const RobotKind& SimKind();     // sim_kind.cpp
const RobotKind& RemoteKind();  // remote_kind.cpp

// The registered kind robot `robot_id` names as its adapter; INVALID_ARGUMENT naming the robot
// and the known kinds for none.
[[nodiscard]] Result<const RobotKind*> KindOf(const std::string& robot_id,
                                              const std::string& adapter);

// Detectors that find objects by category (category, combined).
bool UsesCategories(const std::string& detector);
// seekd's own detectors, on camera frames (the others are the simulator's and the driver's).
bool ReadsFrames(const std::string& detector);

// The parts every kind's robot has from the configuration: its id, call timeout and pose rate.
search::SearchRobot CommonParts(const RobotConfig& config);

}  // namespace seekd::server
