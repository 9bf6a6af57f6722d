#include "seekd/server/robots.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>

#include "seekd/core/names.hpp"
#include "seekd/hw/config_values.hpp"
#include "seekd/hw/guarded.hpp"
#include "seekd/hw/remote_config.hpp"
#include "seekd/hw/sim_config.hpp"
#include "seekd/server/object_models.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/vision/categories.hpp"

namespace seekd::server {
namespace {

// The kinds of robot a configuration entry can name (`adapter:`), each reading its own keys.
struct RobotKind {
  std::string_view name;
  std::string_view own_detector;  // the detector it has of its own
  std::string_view detectors;     // the detectors it takes, as an error message lists them
  bool real_camera;               // its frames show real objects: the category detector reads them
  bool placed_per_map;            // built for each map a search runs on (else connected once)
  Status (*parse_key)(const std::string& key, const YAML::Node& value, const std::string& field,
                      RobotConfig& config, bool& known);
  Status (*check)(const YAML::Node& entry, const RobotConfig& config);
};

constexpr RobotKind kKinds[] = {
    {"sim", "sim", "sim or opencv", false, true,
     [](const std::string& key, const YAML::Node& value, const std::string& field,
        RobotConfig& config,
        bool& known) { return hw::ParseSimKey(key, value, field, config, known); },
     [](const YAML::Node& entry, const RobotConfig&) { return hw::CheckSimEntry(entry); }},
    {"remote", "driver", "driver, opencv, category or combined", true, false,
     [](const std::string& key, const YAML::Node& value, const std::string& field,
        RobotConfig& config,
        bool& known) { return hw::ParseRemoteKey(key, value, field, config.remote, known); },
     [](const YAML::Node&, const RobotConfig& config) {
       return hw::CheckRemoteOptions(config.remote);
     }},
};

const RobotKind* KindOf(std::string_view name) {
  for (const auto& kind : kKinds) {
    if (kind.name == name) return &kind;
  }
  return nullptr;
}

bool UsesCategories(const std::string& detector) {
  return detector == "category" || detector == "combined";
}

// seekd's own detectors, on camera frames (the others are the simulator's and the driver's).
bool ReadsFrames(const std::string& detector) {
  return detector == "opencv" || UsesCategories(detector);
}

// The categories of the named objects that have some.
Result<std::map<std::string, std::vector<std::string>>> CategoriesOf(
    storage::Database& db, const std::vector<std::string>& objects) {
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& name : objects) {
    SEEKD_ASSIGN_OR_RETURN(auto record, storage::ObjectRepository(db).Get(name));
    if (!record.categories.empty()) out[name] = record.categories;
  }
  return out;
}

// The pieces of furniture as the image-based detector and the simulated camera see them.
std::vector<vision::Surface> Furniture(const std::vector<storage::LocationRecord>& locations) {
  std::vector<vision::Surface> out;
  for (const auto& l : locations) out.push_back({l.spec.polygon, l.spec.height_m});
  return out;
}

// The robot's detector, its adapter's own when none is named. The simulator cannot show the
// category detector real objects (its camera draws pictures); its coin toss can follow the
// category detector's measured curve instead.
Status CheckDetector(const RobotKind& kind, RobotConfig& c) {
  if (c.detector.empty()) c.detector = std::string(kind.own_detector);
  const bool categories = UsesCategories(c.detector);
  if (c.detector == kind.own_detector || c.detector == "opencv" ||
      (categories && kind.real_camera)) {
    return Status::Ok();
  }
  if (categories) {
    return Status::InvalidArgument(
        "detector " + c.detector +
        " needs a camera that sees real objects: adapter remote (for the category detector's "
        "measured curve in the simulator: detector sim with detection_curve: "
        "data/category-detector.json)");
  }
  return Status::InvalidArgument("detector must be " + std::string(kind.detectors) + ", not '" +
                                 c.detector + "'");
}

// A key every kind takes; `known` is false for one that is not.
Status ParseCommonKey(const std::string& key, const YAML::Node& value, const std::string& field,
                      RobotConfig& c, bool& known) {
  known = true;
  if (key == "call_timeout_s")
    return hw::SetConfigNumber(c.call_timeout_s, value, field, 0.01, 3600);
  if (key == "pose_updates_hz") return hw::SetConfigNumber(c.pose_updates_hz, value, field, 0, 10);
  if (key == "detector") {
    c.detector = value.as<std::string>();
    return Status::Ok();
  }
  known = false;
  return Status::Ok();
}

Result<RobotConfig> ParseRobot(const YAML::Node& r, std::size_t index) {
  if (!r.IsMap() || !r["id"] || !r["adapter"]) {
    return Status::InvalidArgument("robots[" + std::to_string(index) +
                                   "] needs an id and an adapter");
  }
  RobotConfig c;
  c.id = r["id"].as<std::string>();
  const std::string where = "robot '" + c.id + "'";
  SEEKD_RETURN_IF_ERROR(ValidateDisplayName(c.id, "robot id").WithPrefix(where));
  c.adapter = r["adapter"].as<std::string>();
  const RobotKind* kind = KindOf(c.adapter);
  if (!kind) {
    return Status::InvalidArgument(where + ": unknown adapter type '" + c.adapter +
                                   "' (known: sim, remote)");
  }
  for (const auto& entry : r) {
    const std::string key = entry.first.as<std::string>();
    if (key == "id" || key == "adapter") continue;
    const std::string field = where + ": " + key;
    bool known = true;
    SEEKD_RETURN_IF_ERROR(ParseCommonKey(key, entry.second, field, c, known));
    if (!known) SEEKD_RETURN_IF_ERROR(kind->parse_key(key, entry.second, field, c, known));
    if (!known) {
      return Status::InvalidArgument(where + ": unknown key '" + key + "' for adapter " +
                                     c.adapter);
    }
  }
  SEEKD_RETURN_IF_ERROR(kind->check(r, c).WithPrefix(where));
  SEEKD_RETURN_IF_ERROR(CheckDetector(*kind, c).WithPrefix(where));
  c.remote.robot_id = c.id;
  return c;
}

}  // namespace

Result<std::vector<RobotConfig>> ParseRobots(const YAML::Node& robots) {
  std::vector<RobotConfig> out;
  if (!robots) return out;
  if (!robots.IsSequence()) return Status::InvalidArgument("robots must be a list");
  for (size_t i = 0; i < robots.size(); ++i) {
    SEEKD_ASSIGN_OR_RETURN(auto c, ParseRobot(robots[i], i));
    for (const auto& other : out) {
      if (other.id == c.id)
        return Status::InvalidArgument("robot '" + c.id + "' is declared twice");
    }
    out.push_back(std::move(c));
  }
  return out;
}

Status RobotRegistry::AddConfigured(const RobotConfig& config) {
  std::scoped_lock lock(mutex_);
  if (robots_.count(config.id)) return Status::InvalidArgument("robot '" + config.id + "' exists");
  Entry e;
  e.adapter = config.adapter;
  e.detector = config.detector;
  if (UsesCategories(e.detector)) {
    if (const auto& model = CategoryModel(); !model.ok()) {
      spdlog::error(
          "robot {}: detector {} cannot find objects by category until the model is "
          "installed: {}",
          config.id, e.detector, model.status().message());
    }
  }
  e.active.id = config.id;
  e.active.call_timeout_s = config.call_timeout_s;
  e.active.pose_update_s = config.pose_updates_hz > 0 ? 1 / config.pose_updates_hz : 0;
  if (const RobotKind* kind = KindOf(config.adapter); kind && !kind->placed_per_map) {
    // Connects in the background; the robot is UNAVAILABLE until its driver answers.
    e.remote = std::make_shared<hw::RemoteRobot>(config.remote);
    e.active.robot = std::make_shared<hw::GuardedRobot>(e.remote);
    e.active.detector =
        std::make_shared<hw::GuardedDetector>(std::make_shared<hw::RemoteDetector>(e.remote));
    e.active.clock = e.remote->clock();
    e.active.reconnect_wait_s = config.remote.reconnect_wait_s;
    e.active.await_driver = [remote = e.remote,
                             wait_s = config.remote.reconnect_wait_s](std::stop_token stop) {
      return remote->WaitReady(std::chrono::milliseconds(static_cast<long>(wait_s * 1000)), stop);
    };
    spdlog::info("robot {}: driven through the driver at {}", config.id, config.remote.address);
  } else {
    e.config = config;
  }
  robots_[config.id] = std::move(e);
  return Status::Ok();
}

Status RobotRegistry::AddReady(const std::string& id, const std::string& adapter,
                               hw::RobotAdapter::Ptr robot, hw::Detector::Ptr detector,
                               Clock::Ptr clock, double call_timeout_s, double wall_per_robot_s) {
  std::scoped_lock lock(mutex_);
  if (robots_.count(id)) return Status::InvalidArgument("robot '" + id + "' exists");
  Entry e;
  e.adapter = adapter;
  e.active.id = id;
  e.active.robot = std::make_shared<hw::GuardedRobot>(std::move(robot));
  e.active.detector = std::make_shared<hw::GuardedDetector>(std::move(detector));
  e.active.clock = std::move(clock);
  e.active.call_timeout_s = call_timeout_s;
  e.active.wall_per_robot_s = wall_per_robot_s;
  robots_[id] = std::move(e);
  return Status::Ok();
}

Result<ActiveRobot> RobotRegistry::Acquire(const std::string& robot_id, const std::string& map_id,
                                           const std::string& search_id) {
  std::scoped_lock lock(mutex_);
  auto it = robots_.find(robot_id);
  if (it == robots_.end()) {
    return Status::NotFound("no robot " + Quoted(robot_id) + " (seekctl robot list shows them)");
  }
  Entry& e = it->second;
  if (!e.busy_with.empty()) {
    return Status::FailedPrecondition("robot '" + robot_id + "' is busy with " + e.busy_with +
                                      "; cancel it or wait for it to end");
  }
  if (e.remote) {
    if (Status health = e.remote->Health(); !health.ok()) {
      return Status::Unavailable("robot '" + robot_id + "' is unavailable: " + health.message());
    }
    const double scale = e.remote->info() ? e.remote->info()->time_scale : 1.0;
    e.active.wall_per_robot_s = scale > 0 ? 2.0 / scale : 0.0;
  }
  if (e.config && (e.active_map != map_id || !e.active.robot)) {
    SEEKD_RETURN_IF_ERROR(PlaceSim(e, robot_id, map_id));
  }
  if (e.remote && ReadsFrames(e.detector) && e.active_map != map_id) {
    SEEKD_ASSIGN_OR_RETURN(auto locations, storage::LocationRepository(db_).ListAll(map_id));
    auto detector = VisionDetector(e.detector, std::make_shared<hw::RemoteCamera>(e.remote),
                                   Furniture(locations));
    if (!detector.ok()) return detector.status().WithPrefix("robot '" + robot_id + "'");
    e.active.detector = std::make_shared<hw::GuardedDetector>(std::move(detector).value());
    e.active_map = map_id;
  }
  e.busy_with = search_id;
  return e.active;
}

Status RobotRegistry::PlaceSim(Entry& e, const std::string& robot_id, const std::string& map_id) {
  // Its world is the stored grid and furniture.
  SEEKD_ASSIGN_OR_RETURN(auto grid, storage::MapRepository(db_).LoadGrid(map_id));
  SEEKD_ASSIGN_OR_RETURN(auto locations, storage::LocationRepository(db_).ListAll(map_id));
  hw::SimWorld world;
  world.grid = std::make_shared<const maps::OccupancyGrid>(std::move(grid));
  for (const auto& l : locations) world.furniture.push_back(l.spec.polygon);
  world.objects = e.config->objects;
  auto clock = std::make_shared<VirtualClock>();
  const Pose2D start = e.config->start.value_or(Pose2D{});
  auto sim = std::make_shared<hw::SimRobot>(std::move(world), e.config->sim, start, clock);
  hw::Detector::Ptr detector = std::make_shared<hw::SimDetector>(sim);
  if (e.detector == "opencv") {
    const std::vector<vision::Surface> furniture = Furniture(locations);
    auto camera = std::make_shared<hw::SimCamera>(
        sim, furniture,
        [&models = models_](const std::string& object) { return models.Picture(object); },
        e.config->camera);
    SEEKD_ASSIGN_OR_RETURN(auto vision, VisionDetector(e.detector, std::move(camera), furniture));
    detector = std::move(vision);
  }
  e.active.robot = std::make_shared<hw::GuardedRobot>(sim);
  e.active.detector = std::make_shared<hw::GuardedDetector>(std::move(detector));
  e.active.clock = clock;
  e.active.sim = sim;
  e.active.wall_per_robot_s = e.config->sim.time_scale > 0 ? 2.0 / e.config->sim.time_scale : 0.0;
  e.active_map = map_id;
  spdlog::info("robot {}: simulated robot placed on map {} (detector {})", robot_id, map_id,
               e.detector);
  return Status::Ok();
}

const Result<std::shared_ptr<vision::CategoryDetector>>& RobotRegistry::CategoryModel() {
  if (!category_model_) {
    auto loaded = vision::CategoryDetector::Load(models_dir_);
    if (loaded.ok()) {
      category_model_ = std::shared_ptr<vision::CategoryDetector>(std::move(loaded).value());
      spdlog::info("category detector loaded from {}", models_dir_.string());
    } else {
      category_model_ = loaded.status();
    }
  }
  return *category_model_;
}

Result<hw::Detector::Ptr> RobotRegistry::VisionDetector(const std::string& kind,
                                                        hw::Camera::Ptr camera,
                                                        std::vector<vision::Surface> furniture) {
  hw::ModelSource images;
  if (kind == "opencv" || kind == "combined") {
    images = [&models = models_](const std::vector<std::string>& objects) {
      return models.For(objects);
    };
  }
  hw::CategorySource categories;
  if (UsesCategories(kind)) {
    const auto& model = CategoryModel();
    if (!model.ok()) {
      return Status::FailedPrecondition(
          "detector " + kind + " cannot find objects by category: " + model.status().message());
    }
    categories = {*model, [&db = db_](const std::vector<std::string>& objects) {
                    return CategoriesOf(db, objects);
                  }};
  }
  return hw::Detector::Ptr(std::make_shared<hw::VisionDetector>(
      std::move(camera), std::move(images), std::move(furniture), hw::VisionDetectorOptions{},
      std::move(categories)));
}

Status RobotRegistry::CheckTargets(const std::string& robot_id,
                                   const std::vector<std::string>& targets) {
  std::string detector;
  {
    std::scoped_lock lock(mutex_);
    auto it = robots_.find(robot_id);
    if (it == robots_.end()) return Status::Ok();  // Acquire says NOT_FOUND
    detector = it->second.detector;
  }
  if (detector == "opencv") return CheckImages(robot_id, targets);
  if (!UsesCategories(detector)) return Status::Ok();
  SEEKD_ASSIGN_OR_RETURN(auto categories, CategoriesOf(db_, targets));
  for (const auto& target : targets) {
    if (categories.count(target)) continue;
    if (detector == "combined") {
      auto missing = models_.WithoutImages({target});
      if (!missing.ok()) return missing.status();
      if (missing->empty()) continue;
    }
    return Status::FailedPrecondition(
        "robot '" + robot_id + "' finds objects by category" +
        (detector == "combined" ? " or by their reference images" : "") + ", and '" + target +
        "' has no category; give it one with: seekctl object categories " + target +
        " CATEGORY (known: " + vision::KnownCategoryNames() + ")" +
        (detector == "combined"
             ? ", or a photo with: seekctl object image add " + target + " PHOTO.jpg"
             : ""));
  }
  return Status::Ok();
}

Status RobotRegistry::CheckImages(const std::string& robot_id,
                                  const std::vector<std::string>& targets) {
  SEEKD_ASSIGN_OR_RETURN(auto missing, models_.WithoutImages(targets));
  if (missing.empty()) return Status::Ok();
  return Status::FailedPrecondition(
      "robot '" + robot_id + "' recognises objects by their reference images, and '" +
      missing.front() + "' has none; add a photo of it with: seekctl object image add " +
      missing.front() + " PHOTO.jpg");
}

void RobotRegistry::Release(const std::string& robot_id) {
  std::scoped_lock lock(mutex_);
  if (auto it = robots_.find(robot_id); it != robots_.end()) it->second.busy_with.clear();
}

RobotStatus RobotRegistry::StatusOf(const std::string& id, Entry& e) {
  RobotStatus s{id, e.adapter, e.busy_with, std::nullopt, ""};
  if (e.remote) {
    if (Status health = e.remote->Health(); !health.ok()) {
      s.unavailable = health.message();
      return s;
    }
  }
  if (e.active.robot) {
    auto pose = e.active.robot->GetPose(std::chrono::steady_clock::now() + std::chrono::seconds(1));
    if (pose.ok()) s.pose = *pose;
  }
  return s;
}

std::shared_ptr<hw::SimRobot> RobotRegistry::SimOf(const std::string& robot_id) {
  std::scoped_lock lock(mutex_);
  auto it = robots_.find(robot_id);
  return it == robots_.end() ? nullptr : it->second.active.sim;
}

std::vector<RobotStatus> RobotRegistry::List() {
  std::scoped_lock lock(mutex_);
  std::vector<RobotStatus> out;
  for (auto& [id, e] : robots_) out.push_back(StatusOf(id, e));
  return out;
}

Result<RobotStatus> RobotRegistry::Get(const std::string& robot_id) {
  std::scoped_lock lock(mutex_);
  auto it = robots_.find(robot_id);
  if (it == robots_.end()) return Status::NotFound("no robot " + Quoted(robot_id));
  return StatusOf(robot_id, it->second);
}

}  // namespace seekd::server
