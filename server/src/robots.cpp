#include "seekd/server/robots.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "seekd/core/names.hpp"
#include "seekd/hw/guarded.hpp"
#include "seekd/storage/repositories.hpp"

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

}  // namespace

Result<std::vector<RobotConfig>> ParseRobots(const YAML::Node& robots) {
  std::vector<RobotConfig> out;
  if (!robots) return out;
  if (!robots.IsSequence()) return Status::InvalidArgument("robots must be a list");
  for (size_t i = 0; i < robots.size(); ++i) {
    const YAML::Node r = robots[i];
    RobotConfig c;
    if (!r.IsMap() || !r["id"] || !r["adapter"]) {
      return Status::InvalidArgument("robots[" + std::to_string(i) +
                                     "] needs an id and an adapter");
    }
    c.id = r["id"].as<std::string>();
    const std::string where = "robot '" + c.id + "'";
    SEEKD_RETURN_IF_ERROR(ValidateDisplayName(c.id, "robot id").WithPrefix(where));
    for (const auto& other : out) {
      if (other.id == c.id) return Status::InvalidArgument(where + " is declared twice");
    }
    c.adapter = r["adapter"].as<std::string>();
    if (c.adapter != "sim") {
      return Status::InvalidArgument(where + ": unknown adapter type '" + c.adapter +
                                     "' (known: sim)");
    }
    for (const auto& entry : r) {
      const std::string key = entry.first.as<std::string>();
      const YAML::Node v = entry.second;
      const std::string field = where + ": " + key;
      auto set = [&](double& target, double lo, double hi) -> Status {
        auto n = Number(v, field, lo, hi);
        if (!n.ok()) return n.status();
        target = *n;
        return Status::Ok();
      };
      if (key == "id" || key == "adapter") continue;
      if (key == "noise")
        c.sim.noise = v.as<bool>(false);
      else if (key == "seed")
        c.sim.seed = v.as<std::uint64_t>(1);
      else if (key == "time_scale")
        SEEKD_RETURN_IF_ERROR(set(c.sim.time_scale, 0, 1e6));
      else if (key == "max_linear_mps")
        SEEKD_RETURN_IF_ERROR(set(c.sim.max_linear_mps, 0.01, 5));
      else if (key == "max_angular_rps")
        SEEKD_RETURN_IF_ERROR(set(c.sim.max_angular_rps, 0.01, 10));
      else if (key == "robot_radius_m")
        SEEKD_RETURN_IF_ERROR(set(c.sim.robot_radius_m, 0.05, 2));
      else if (key == "camera_range_m")
        SEEKD_RETURN_IF_ERROR(set(c.sim.camera_range_m, 0.1, 20));
      else if (key == "camera_fov_deg") {
        double deg = 60;
        SEEKD_RETURN_IF_ERROR(set(deg, 1, 360));
        c.sim.camera_fov_rad = deg * M_PI / 180;
      } else if (key == "detect_probability")
        SEEKD_RETURN_IF_ERROR(set(c.sim.detect_probability, 0, 1));
      else if (key == "false_alarm_rate")
        SEEKD_RETURN_IF_ERROR(set(c.sim.false_alarm_rate, 0, 1));
      else if (key == "loss_per_m")
        SEEKD_RETURN_IF_ERROR(set(c.sim.loss_per_m, 0, 1));
      else if (key == "drift_per_m")
        SEEKD_RETURN_IF_ERROR(set(c.sim.drift_per_m, 0, 1));
      else if (key == "correction_per_m")
        SEEKD_RETURN_IF_ERROR(set(c.sim.correction_per_m, 0, 10));
      else if (key == "relocalise_keep")
        SEEKD_RETURN_IF_ERROR(set(c.sim.relocalise_keep, 0, 1));
      else if (key == "recovery_s")
        SEEKD_RETURN_IF_ERROR(set(c.sim.recovery_s, 0, 600));
      else if (key == "call_timeout_s")
        SEEKD_RETURN_IF_ERROR(set(c.call_timeout_s, 0.01, 3600));
      else if (key == "start") {
        if (!v.IsSequence() || v.size() < 2)
          return Status::InvalidArgument(field + " must be [x, y, yaw]");
        hw::Pose2D p;
        p.x = v[0].as<double>();
        p.y = v[1].as<double>();
        p.yaw = v.size() > 2 ? v[2].as<double>() : 0.0;
        c.start = p;
      } else if (key == "objects") {
        if (!v.IsSequence())
          return Status::InvalidArgument(field + " must be a list of {object, xy}");
        for (const auto& o : v) {
          if (!o["object"] || !o["xy"] || !o["xy"].IsSequence() || o["xy"].size() != 2) {
            return Status::InvalidArgument(field + " entries need object and xy: [x, y]");
          }
          c.objects.push_back(
              {o["object"].as<std::string>(), {o["xy"][0].as<double>(), o["xy"][1].as<double>()}});
        }
      } else {
        return Status::InvalidArgument(where + ": unknown key '" + key + "'");
      }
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
  e.config = config;
  e.active.id = config.id;
  e.active.call_timeout_s = config.call_timeout_s;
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
  e.active = {id,
              std::make_shared<hw::GuardedRobot>(std::move(robot)),
              std::make_shared<hw::GuardedDetector>(std::move(detector)),
              std::move(clock),
              call_timeout_s,
              wall_per_robot_s,
              nullptr};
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
  if (e.config && (e.active_map != map_id || !e.active.robot)) {
    // Place a simulated robot on this map: its world is the stored grid and furniture.
    auto grid = storage::MapRepository(db_).LoadGrid(map_id);
    if (!grid.ok()) return grid.status();
    auto locations = storage::LocationRepository(db_).ListAll(map_id);
    if (!locations.ok()) return locations.status();
    hw::SimWorld world;
    world.grid = std::make_shared<const maps::OccupancyGrid>(std::move(grid).value());
    for (const auto& l : *locations) world.furniture.push_back(l.spec.polygon);
    world.objects = e.config->objects;
    auto clock = std::make_shared<VirtualClock>();
    const hw::Pose2D start = e.config->start.value_or(hw::Pose2D{});
    auto sim = std::make_shared<hw::SimRobot>(std::move(world), e.config->sim, start, clock);
    e.active.robot = std::make_shared<hw::GuardedRobot>(sim);
    e.active.detector =
        std::make_shared<hw::GuardedDetector>(std::make_shared<hw::SimDetector>(sim));
    e.active.clock = clock;
    e.active.sim = sim;
    e.active.wall_per_robot_s = e.config->sim.time_scale > 0 ? 2.0 / e.config->sim.time_scale : 0.0;
    e.active_map = map_id;
    spdlog::info("robot {}: simulated robot placed on map {}", robot_id, map_id);
  }
  e.busy_with = search_id;
  return e.active;
}

void RobotRegistry::Release(const std::string& robot_id) {
  std::scoped_lock lock(mutex_);
  if (auto it = robots_.find(robot_id); it != robots_.end()) it->second.busy_with.clear();
}

RobotStatus RobotRegistry::StatusOf(const std::string& id, Entry& e) {
  RobotStatus s{id, e.adapter, e.busy_with, std::nullopt};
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
