#include "seekd/server/robots.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>

#include "robot_kinds.hpp"
#include "seekd/core/names.hpp"
#include "seekd/hw/config_values.hpp"
#include "seekd/hw/guarded.hpp"
#include "seekd/server/object_models.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/vision/categories.hpp"

namespace seekd::server {
namespace {

// A detector that tells how long each of its attempts took, in wall time.
class TimedDetector final : public hw::Detector {
 public:
  TimedDetector(hw::Detector::Ptr inner, std::string robot_id,
                RobotRegistry::DetectorObserver observer)
      : inner_(std::move(inner)), robot_id_(std::move(robot_id)), observer_(std::move(observer)) {}
  Result<std::vector<hw::Detection>> Detect(const std::vector<std::string>& targets,
                                            double budget_s, hw::Deadline deadline) override {
    const auto t0 = std::chrono::steady_clock::now();
    auto seen = inner_->Detect(targets, budget_s, deadline);
    observer_(robot_id_,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return seen;
  }

 private:
  hw::Detector::Ptr inner_;
  std::string robot_id_;
  RobotRegistry::DetectorObserver observer_;
};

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
  if (key == "speed_mps" || key == "angular_rps") {
    auto& target = key == "speed_mps" ? c.pace.speed_mps : c.pace.angular_rps;
    target = 0;
    return hw::SetConfigNumber(*target, value, field, 0.001, 10);
  }
  if (key == "detection_probability" || key == "false_alarm_rate") {
    auto& model = c.pace.detector;
    if (!model) model.emplace();
    auto& target = key == "detection_probability" ? model->detection : model->false_alarm;
    return hw::SetConfigNumber(target, value, field, 0, 1);
  }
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
  SEEKD_ASSIGN_OR_RETURN(const RobotKind* kind, KindOf(c.id, c.adapter));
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
  if (c.pace.detector) {
    SEEKD_RETURN_IF_ERROR(c.pace.detector->Validate().WithPrefix(
        where + ": detection_probability and false_alarm_rate"));
  }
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

// The stored maps and furniture, the objects' pictures and the category model, for the kinds.
class StoredSupport final : public KindSupport {
 public:
  StoredSupport(storage::Database& db, ObjectModels& models, std::filesystem::path models_dir)
      : db_(db), models_(models), models_dir_(std::move(models_dir)) {}

  Result<maps::OccupancyGrid> Grid(const std::string& map_id) override {
    return storage::MapRepository(db_).LoadGrid(map_id);
  }

  Result<Furniture> FurnitureOf(const std::string& map_id) override {
    SEEKD_ASSIGN_OR_RETURN(auto locations, storage::LocationRepository(db_).ListAll(map_id));
    Furniture out;
    for (const auto& l : locations) {
      out.pieces.push_back(l.spec.polygon);
      if (l.spec.levels.empty()) {
        out.levels.emplace_back();
        out.surfaces.push_back({l.spec.polygon, l.spec.height_m});
        continue;
      }
      out.levels.push_back(maps::LevelsOf(l.spec));
      // The highest first: what lies on the piece without a height is drawn on its top.
      for (auto level = out.levels.back().rbegin(); level != out.levels.back().rend(); ++level) {
        out.surfaces.push_back({level->polygon, level->height_m});
      }
    }
    return out;
  }

  hw::SimCamera::PictureSource Pictures() override {
    return [&models = models_](const std::string& object) { return models.Picture(object); };
  }

  Result<hw::Detector::Ptr> VisionDetector(const std::string& detector, hw::Camera::Ptr camera,
                                           std::vector<vision::Surface> furniture) override;

  // The category detector, loaded at the first call; the load's error on every call after a
  // failed one (a restart after installing the model retries). Called with the registry's
  // mutex held.
  const Result<std::shared_ptr<vision::CategoryDetector>>& CategoryModel();

 private:
  storage::Database& db_;
  ObjectModels& models_;
  std::filesystem::path models_dir_;
  std::optional<Result<std::shared_ptr<vision::CategoryDetector>>> category_model_;
};

const Result<std::shared_ptr<vision::CategoryDetector>>& StoredSupport::CategoryModel() {
  if (!category_model_) {
    auto loaded = vision::CategoryDetector::Load(models_dir_);
    if (loaded.ok()) {
      category_model_ = std::shared_ptr<vision::CategoryDetector>(std::move(loaded).value());
      SPDLOG_INFO("category detector loaded from {}", models_dir_.string());
    } else {
      category_model_ = loaded.status();
    }
  }
  return *category_model_;
}

Result<hw::Detector::Ptr> StoredSupport::VisionDetector(const std::string& detector,
                                                        hw::Camera::Ptr camera,
                                                        std::vector<vision::Surface> furniture) {
  hw::ModelSource images;
  if (detector == "opencv" || detector == "combined") {
    images = [&models = models_](const std::vector<std::string>& objects) {
      return models.For(objects);
    };
  }
  hw::CategorySource categories;
  if (UsesCategories(detector)) {
    const auto& model = CategoryModel();
    if (!model.ok()) {
      return Status::FailedPrecondition(
          "detector " + detector + " cannot find objects by category: " + model.status().message());
    }
    categories = {*model, [&db = db_](const std::vector<std::string>& objects) {
                    return CategoriesOf(db, objects);
                  }};
  }
  return hw::Detector::Ptr(std::make_shared<hw::VisionDetector>(
      std::move(camera), std::move(images), std::move(furniture), hw::VisionDetectorOptions{},
      std::move(categories)));
}

namespace {

// A robot handed in ready-made: the same parts on every map.
class ReadyRobot final : public KindRobot {
 public:
  explicit ReadyRobot(search::SearchRobot parts) : parts_(std::move(parts)) {}
  Result<search::SearchRobot> ForMap(const std::string&, KindSupport&) override { return parts_; }
  const search::SearchRobot& Parts() const override { return parts_; }
  hw::RobotAdapter::Ptr Robot() override { return parts_.robot; }

 private:
  search::SearchRobot parts_;
};

}  // namespace

RobotRegistry::RobotRegistry(storage::Database& db, ObjectModels& models,
                             std::filesystem::path models_dir)
    : db_(db),
      models_(models),
      support_(std::make_unique<StoredSupport>(db, models, std::move(models_dir))) {}

RobotRegistry::~RobotRegistry() = default;

Status RobotRegistry::CheckFree(const std::string& id) const {
  if (robots_.count(id)) return Status::InvalidArgument("robot '" + id + "' exists");
  return Status::Ok();
}

Status RobotRegistry::AddConfigured(const RobotConfig& config) {
  std::scoped_lock lock(mutex_);
  SEEKD_RETURN_IF_ERROR(CheckFree(config.id));  // before its kind builds it (and connects)
  SEEKD_ASSIGN_OR_RETURN(const RobotKind* kind, KindOf(config.id, config.adapter));
  if (UsesCategories(config.detector)) {
    if (const auto& model = support_->CategoryModel(); !model.ok()) {
      SPDLOG_ERROR(
          "robot {}: detector {} cannot find objects by category until the model is "
          "installed: {}",
          config.id, config.detector, model.status().message());
    }
  }
  robots_[config.id] = {config.adapter, config.detector, kind->build(config), ""};
  return Status::Ok();
}

Status RobotRegistry::AddReady(const std::string& id, const std::string& adapter,
                               hw::RobotAdapter::Ptr robot, hw::Detector::Ptr detector,
                               Clock::Ptr clock, double call_timeout_s, double wall_per_robot_s) {
  std::scoped_lock lock(mutex_);
  SEEKD_RETURN_IF_ERROR(CheckFree(id));
  search::SearchRobot parts;
  parts.id = id;
  parts.robot = std::make_shared<hw::GuardedRobot>(std::move(robot));
  parts.detector = std::make_shared<hw::GuardedDetector>(std::move(detector));
  parts.clock = std::move(clock);
  parts.call_timeout_s = call_timeout_s;
  parts.wall_per_robot_s = wall_per_robot_s;
  robots_[id] = {adapter, "", std::make_unique<ReadyRobot>(std::move(parts)), ""};
  return Status::Ok();
}

Result<search::SearchRobot> RobotRegistry::Acquire(const std::string& robot_id,
                                                   const std::string& map_id,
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
  SEEKD_ASSIGN_OR_RETURN(auto parts, e.robot->ForMap(map_id, *support_));
  if (detector_observer_) {
    parts.detector = std::make_shared<TimedDetector>(parts.detector, robot_id, detector_observer_);
  }
  e.busy_with = search_id;
  return parts;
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
  if (Status health = e.robot->Health(); !health.ok()) {
    s.unavailable = health.message();
    return s;
  }
  if (auto robot = e.robot->Robot()) {
    auto pose = robot->GetPose(std::chrono::steady_clock::now() + std::chrono::seconds(1));
    if (pose.ok()) s.pose = *pose;
  }
  return s;
}

std::optional<hw::SimStats> RobotRegistry::StatsOf(const std::string& robot_id) {
  std::scoped_lock lock(mutex_);
  auto it = robots_.find(robot_id);
  if (it == robots_.end()) return std::nullopt;
  return it->second.robot->Stats();
}

std::vector<RobotStatus> RobotRegistry::List() {
  std::scoped_lock lock(mutex_);
  std::vector<RobotStatus> out;
  for (auto& [id, e] : robots_) out.push_back(StatusOf(id, e));
  return out;
}

std::vector<std::pair<std::string, std::string>> RobotRegistry::Assignments() {
  std::scoped_lock lock(mutex_);
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [id, e] : robots_) out.emplace_back(id, e.busy_with);
  return out;
}

Result<RobotStatus> RobotRegistry::Get(const std::string& robot_id) {
  std::scoped_lock lock(mutex_);
  auto it = robots_.find(robot_id);
  if (it == robots_.end()) return Status::NotFound("no robot " + Quoted(robot_id));
  return StatusOf(robot_id, it->second);
}

Result<RobotPlanning> RobotRegistry::PlanningOf(const std::string& robot_id) {
  std::scoped_lock lock(mutex_);
  auto it = robots_.find(robot_id);
  if (it == robots_.end()) {
    return Status::NotFound("no robot " + Quoted(robot_id) + " (seekctl robot list shows them)");
  }
  const search::SearchRobot& parts = it->second.robot->Parts();
  const std::optional<Pose2D> pose = StatusOf(robot_id, it->second).pose;
  return RobotPlanning{parts.pace, pose ? pose : it->second.robot->Start()};
}

}  // namespace seekd::server
