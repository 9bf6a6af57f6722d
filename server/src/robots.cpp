#include "seekd/server/robots.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "seekd/core/names.hpp"
#include "seekd/hw/guarded.hpp"
#include "seekd/server/object_models.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/vision/categories.hpp"

namespace seekd::server {
namespace {

Result<double> Number(const YAML::Node& node, const std::string& where, double lo, double hi) {
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    return Status::InvalidArgument(where + " must be a number");
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    return Status::InvalidArgument(where + " must lie in [" + std::to_string(lo) + ", " +
                                   std::to_string(hi) + "]");
  }
  return v;
}

Status Set(double& target, const YAML::Node& v, const std::string& field, double lo, double hi) {
  auto n = Number(v, field, lo, hi);
  if (!n.ok()) return n.status();
  target = *n;
  return Status::Ok();
}

Status ParsePose(const YAML::Node& v, const std::string& field, Pose2D& out) {
  if (!v.IsSequence() || v.size() < 2)
    return Status::InvalidArgument(field + " must be [x, y, yaw]");
  out.x = v[0].as<double>();
  out.y = v[1].as<double>();
  out.yaw = v.size() > 2 ? v[2].as<double>() : 0.0;
  return Status::Ok();
}

Status ParseObjects(const YAML::Node& v, const std::string& field,
                    std::vector<hw::SimObject>& out) {
  if (!v.IsSequence()) return Status::InvalidArgument(field + " must be a list of {object, xy}");
  for (const auto& o : v) {
    if (!o["object"] || !o["xy"] || !o["xy"].IsSequence() || o["xy"].size() != 2) {
      return Status::InvalidArgument(field + " entries need object and xy: [x, y]");
    }
    out.push_back(
        {o["object"].as<std::string>(), {o["xy"][0].as<double>(), o["xy"][1].as<double>()}});
  }
  return Status::Ok();
}

// One key of an `adapter: sim` entry; `known` is false for a key sim does not take.
Status ParseSimKey(const std::string& key, const YAML::Node& v, const std::string& field,
                   RobotConfig& c, bool& known) {
  known = true;
  hw::SimOptions& o = c.sim;
  if (key == "noise") {
    o.noise = v.as<bool>(false);
  } else if (key == "seed") {
    o.seed = v.as<std::uint64_t>(1);
  } else if (key == "camera_fov_deg") {
    double deg = 60;
    SEEKD_RETURN_IF_ERROR(Set(deg, v, field, 1, 360));
    o.camera_fov_rad = deg * M_PI / 180;
  } else if (key == "start") {
    c.start.emplace();
    return ParsePose(v, field, *c.start);
  } else if (key == "objects") {
    return ParseObjects(v, field, c.objects);
  } else if (key == "detection_curve") {
    return LoadDetectionCurve(v.as<std::string>(), o).WithPrefix(field);
  } else {
    const std::map<std::string, std::tuple<double*, double, double>> numbers = {
        {"time_scale", {&o.time_scale, 0, 1e6}},
        {"max_linear_mps", {&o.max_linear_mps, 0.01, 5}},
        {"max_angular_rps", {&o.max_angular_rps, 0.01, 10}},
        {"robot_radius_m", {&o.robot_radius_m, 0.05, 2}},
        {"camera_range_m", {&o.camera_range_m, 0.1, 20}},
        {"detect_probability", {&o.detect_probability, 0, 1}},
        {"false_alarm_rate", {&o.false_alarm_rate, 0, 1}},
        {"loss_per_m", {&o.loss_per_m, 0, 1}},
        {"drift_per_m", {&o.drift_per_m, 0, 1}},
        {"correction_per_m", {&o.correction_per_m, 0, 10}},
        {"relocalise_keep", {&o.relocalise_keep, 0, 1}},
        {"recovery_s", {&o.recovery_s, 0, 600}},
        {"object_width_m", {&o.object_width_m, 0.01, 5}},
    };
    auto it = numbers.find(key);
    if (it == numbers.end()) {
      known = false;
      return Status::Ok();
    }
    const auto& [target, lo, hi] = it->second;
    return Set(*target, v, field, lo, hi);
  }
  return Status::Ok();
}

// The simulated camera of a robot with detector opencv.
Status ParseCamera(const YAML::Node& v, const std::string& field, hw::SimCameraOptions& o) {
  if (!v.IsMap()) return Status::InvalidArgument(field + " must be a map of camera settings");
  double pitch_deg = o.pitch_rad * 180 / M_PI;
  const std::map<std::string, std::tuple<double*, double, double>> numbers = {
      {"height_m", {&o.height_m, 0.1, 3}},
      {"pitch_deg", {&pitch_deg, -30, 80}},
      {"object_width_m", {&o.object_width_m, 0.02, 2}},
      {"capture_s", {&o.capture_s, 0, 10}},
      {"blur_px", {&o.conditions.blur_sigma_px, 0, 10}},
      {"noise_sd", {&o.conditions.noise_sd, 0, 100}},
  };
  for (const auto& entry : v) {
    const std::string key = entry.first.as<std::string>();
    auto it = numbers.find(key);
    if (it == numbers.end()) {
      return Status::InvalidArgument(field + ": unknown key '" + key +
                                     "' (known: height_m, pitch_deg, object_width_m, capture_s, "
                                     "blur_px, noise_sd)");
    }
    const auto& [target, lo, hi] = it->second;
    SEEKD_RETURN_IF_ERROR(Set(*target, entry.second, field + "." + key, lo, hi));
  }
  o.pitch_rad = pitch_deg * M_PI / 180;
  return Status::Ok();
}

Result<std::string> ReadPem(const YAML::Node& v, const std::string& field) {
  const std::string path = v.as<std::string>();
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InvalidArgument(field + ": cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// One key of an `adapter: remote` entry; `known` is false for a key remote does not take.
Status ParseRemoteKey(const std::string& key, const YAML::Node& v, const std::string& field,
                      RobotConfig& c, bool& known) {
  known = true;
  hw::RemoteOptions& o = c.remote;
  std::string* pem = key == "tls_ca"     ? &o.tls_ca_pem
                     : key == "tls_cert" ? &o.tls_cert_pem
                     : key == "tls_key"  ? &o.tls_key_pem
                                         : nullptr;
  if (key == "address") {
    o.address = v.as<std::string>();
    if (o.address.empty()) return Status::InvalidArgument(field + " must be host:port");
  } else if (pem) {
    auto text = ReadPem(v, field);
    if (!text.ok()) return text.status();
    *pem = std::move(text).value();
  } else if (key == "tls_server_name") {
    o.tls_server_name = v.as<std::string>();
  } else if (key == "lease_s") {
    return Set(o.lease_s, v, field, 0.1, 1);
  } else if (key == "connect_timeout_s") {
    return Set(o.connect_timeout_s, v, field, 0.1, 60);
  } else if (key == "reconnect_wait_s") {
    return Set(o.reconnect_wait_s, v, field, 0, 3600);
  } else if (key == "backoff_max_s") {
    return Set(o.backoff_max_s, v, field, 0.1, 300);
  } else {
    known = false;
  }
  return Status::Ok();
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
    auto record = storage::ObjectRepository(db).Get(name);
    if (!record.ok()) return record.status();
    if (!record->categories.empty()) out[name] = record->categories;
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
Status CheckDetector(RobotConfig& c) {
  const std::string own = c.adapter == "sim" ? "sim" : "driver";
  if (c.detector.empty()) c.detector = own;
  const bool categories = UsesCategories(c.detector);
  if (c.detector == own || c.detector == "opencv" || (categories && c.adapter == "remote")) {
    return Status::Ok();
  }
  if (categories) {
    return Status::InvalidArgument(
        "detector " + c.detector +
        " needs a camera that sees real objects: adapter remote (for the category detector's "
        "measured curve in the simulator: detector sim with detection_curve: "
        "data/category-detector.json)");
  }
  const std::string known =
      c.adapter == "remote" ? "driver, opencv, category or combined" : "sim or opencv";
  return Status::InvalidArgument("detector must be " + known + ", not '" + c.detector + "'");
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
  if (c.adapter != "sim" && c.adapter != "remote") {
    return Status::InvalidArgument(where + ": unknown adapter type '" + c.adapter +
                                   "' (known: sim, remote)");
  }
  const auto parse_key = c.adapter == "sim" ? ParseSimKey : ParseRemoteKey;
  for (const auto& entry : r) {
    const std::string key = entry.first.as<std::string>();
    if (key == "id" || key == "adapter") continue;
    const std::string field = where + ": " + key;
    bool known = true;
    if (key == "call_timeout_s") {
      SEEKD_RETURN_IF_ERROR(Set(c.call_timeout_s, entry.second, field, 0.01, 3600));
    } else if (key == "pose_updates_hz") {
      SEEKD_RETURN_IF_ERROR(Set(c.pose_updates_hz, entry.second, field, 0, 10));
    } else if (key == "detector") {
      c.detector = entry.second.as<std::string>();
    } else if (key == "camera" && c.adapter == "sim") {
      SEEKD_RETURN_IF_ERROR(ParseCamera(entry.second, field, c.camera));
    } else {
      SEEKD_RETURN_IF_ERROR(parse_key(key, entry.second, field, c, known));
    }
    if (!known) {
      return Status::InvalidArgument(where + ": unknown key '" + key + "' for adapter " +
                                     c.adapter);
    }
  }
  if (c.adapter == "remote" && c.remote.address.empty()) {
    return Status::InvalidArgument(where + ": adapter remote needs an address (host:port)");
  }
  SEEKD_RETURN_IF_ERROR(CheckDetector(c).WithPrefix(where));
  if (r["detection_curve"] && r["false_alarm_rate"]) {
    return Status::InvalidArgument(where + ": detection_curve sets the false alarm rate too; "
                                   "drop false_alarm_rate");
  }
  c.remote.robot_id = c.id;
  return c;
}

}  // namespace

Status LoadDetectionCurve(const std::string& path, hw::SimOptions& options) {
  std::ifstream in(path);
  const nlohmann::json root = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  const std::string where = "detection curve '" + path + "'";
  if (!in.is_open()) return Status::InvalidArgument(where + " cannot be read");
  const auto number = [](const nlohmann::json& j, const char* key) {
    return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : -1.0;
  };
  if (root.is_discarded() || !root.contains("curve") || !root["curve"].is_array() ||
      root["curve"].empty() || !(number(root, "false_alarm_rate") >= 0)) {
    return Status::InvalidArgument(where + " is not a curve with a false_alarm_rate (as "
                                   "seekd-lab --category-study writes)");
  }
  std::vector<hw::DetectionPoint> curve;
  for (const auto& p : root["curve"]) {
    const hw::DetectionPoint point{number(p, "width_share"), number(p, "probability")};
    const bool sorted = curve.empty() || point.width_share > curve.back().width_share;
    if (!(point.width_share > 0 && point.probability >= 0 && point.probability <= 1 && sorted)) {
      return Status::InvalidArgument(where + ": points need width_share > 0, increasing, and a "
                                     "probability in [0, 1]");
    }
    curve.push_back(point);
  }
  options.detection_curve = std::move(curve);
  options.false_alarm_rate = std::clamp(root["false_alarm_rate"].get<double>(), 0.0, 1.0);
  return Status::Ok();
}

Result<std::vector<RobotConfig>> ParseRobots(const YAML::Node& robots) {
  std::vector<RobotConfig> out;
  if (!robots) return out;
  if (!robots.IsSequence()) return Status::InvalidArgument("robots must be a list");
  for (size_t i = 0; i < robots.size(); ++i) {
    auto c = ParseRobot(robots[i], i);
    if (!c.ok()) return c.status();
    for (const auto& other : out) {
      if (other.id == c->id)
        return Status::InvalidArgument("robot '" + c->id + "' is declared twice");
    }
    out.push_back(std::move(c).value());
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
      spdlog::error("robot {}: detector {} cannot find objects by category until the model is "
                    "installed: {}", config.id, e.detector, model.status().message());
    }
  }
  e.active.id = config.id;
  e.active.call_timeout_s = config.call_timeout_s;
  e.active.pose_update_s = config.pose_updates_hz > 0 ? 1 / config.pose_updates_hz : 0;
  if (config.adapter == "remote") {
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
    auto locations = storage::LocationRepository(db_).ListAll(map_id);
    if (!locations.ok()) return locations.status();
    auto detector = VisionDetector(e.detector, std::make_shared<hw::RemoteCamera>(e.remote),
                                   Furniture(*locations));
    if (!detector.ok()) return detector.status().WithPrefix("robot '" + robot_id + "'");
    e.active.detector = std::make_shared<hw::GuardedDetector>(std::move(detector).value());
    e.active_map = map_id;
  }
  e.busy_with = search_id;
  return e.active;
}

Status RobotRegistry::PlaceSim(Entry& e, const std::string& robot_id, const std::string& map_id) {
  // Its world is the stored grid and furniture.
  auto grid = storage::MapRepository(db_).LoadGrid(map_id);
  if (!grid.ok()) return grid.status();
  auto locations = storage::LocationRepository(db_).ListAll(map_id);
  if (!locations.ok()) return locations.status();
  hw::SimWorld world;
  world.grid = std::make_shared<const maps::OccupancyGrid>(std::move(grid).value());
  for (const auto& l : *locations) world.furniture.push_back(l.spec.polygon);
  world.objects = e.config->objects;
  auto clock = std::make_shared<VirtualClock>();
  const Pose2D start = e.config->start.value_or(Pose2D{});
  auto sim = std::make_shared<hw::SimRobot>(std::move(world), e.config->sim, start, clock);
  hw::Detector::Ptr detector = std::make_shared<hw::SimDetector>(sim);
  if (e.detector == "opencv") {
    const std::vector<vision::Surface> furniture = Furniture(*locations);
    auto camera = std::make_shared<hw::SimCamera>(
        sim, furniture,
        [&models = models_](const std::string& object) { return models.Picture(object); },
        e.config->camera);
    auto vision = VisionDetector(e.detector, std::move(camera), furniture);
    if (!vision.ok()) return vision.status();
    detector = std::move(vision).value();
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
      return Status::FailedPrecondition("detector " + kind + " cannot find objects by category: " +
                                        model.status().message());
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
  auto categories = CategoriesOf(db_, targets);
  if (!categories.ok()) return categories.status();
  for (const auto& target : targets) {
    if (categories->count(target)) continue;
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
        (detector == "combined" ? ", or a photo with: seekctl object image add " + target +
                                      " PHOTO.jpg"
                                : ""));
  }
  return Status::Ok();
}

Status RobotRegistry::CheckImages(const std::string& robot_id,
                                  const std::vector<std::string>& targets) {
  auto missing = models_.WithoutImages(targets);
  if (!missing.ok()) return missing.status();
  if (missing->empty()) return Status::Ok();
  return Status::FailedPrecondition(
      "robot '" + robot_id + "' recognises objects by their reference images, and '" +
      missing->front() + "' has none; add a photo of it with: seekctl object image add " +
      missing->front() + " PHOTO.jpg");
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
