// adapter: sim — a simulated robot, placed on the map of each search it runs: its world is the
// stored grid and furniture, its ground truth the configuration's objects.

#include <spdlog/spdlog.h>

#include "robot_kinds.hpp"
#include "seekd/hw/guarded.hpp"
#include "seekd/hw/sim/config.hpp"

namespace seekd::server {
namespace {

class SimKindRobot final : public KindRobot {
 public:
  explicit SimKindRobot(const RobotConfig& config) : config_(config), active_(CommonParts(config)) {
    active_.pace.speed_mps = config.sim.max_linear_mps;  // what it drives at, and so plans with
    active_.pace.angular_rps = config.sim.max_angular_rps;
  }

  Result<search::SearchRobot> ForMap(const std::string& map_id, KindSupport& support) override {
    if (!sim_ || map_ != map_id) SEEKD_RETURN_IF_ERROR(PlaceOn(map_id, support));
    return active_;
  }

  hw::RobotAdapter::Ptr Robot() override { return active_.robot; }
  const search::SearchRobot& Parts() const override { return active_; }
  std::optional<Pose2D> Start() const override { return config_.start; }

  std::optional<hw::SimStats> Stats() const override {
    if (!sim_) return std::nullopt;
    return sim_->stats();
  }

 private:
  Status PlaceOn(const std::string& map_id, KindSupport& support) {
    SEEKD_ASSIGN_OR_RETURN(auto grid, support.Grid(map_id));
    SEEKD_ASSIGN_OR_RETURN(auto furniture, support.FurnitureOf(map_id));
    hw::SimWorld world;
    world.grid = std::make_shared<const maps::OccupancyGrid>(std::move(grid));
    world.furniture = std::move(furniture.pieces);
    world.levels = std::move(furniture.levels);
    world.objects = config_.objects;
    auto clock = std::make_shared<VirtualClock>();
    auto sim = std::make_shared<hw::SimRobot>(std::move(world), config_.sim,
                                              config_.start.value_or(Pose2D{}), clock);
    SEEKD_ASSIGN_OR_RETURN(auto detector, DetectorOf(sim, std::move(furniture.surfaces), support));
    // Unpaced, the simulator's calls and its coin toss are computation only (recognition in
    // its rendered camera keeps the worker and its deadline, as any detector).
    const auto calls =
        sim->AnswersAtOnce() ? hw::GuardCalls::kOnCallersThread : hw::GuardCalls::kOnWorker;
    const auto detector_calls = config_.detector == "opencv" ? hw::GuardCalls::kOnWorker : calls;
    active_.robot = std::make_shared<hw::GuardedRobot>(sim, calls);
    active_.detector = std::make_shared<hw::GuardedDetector>(std::move(detector), detector_calls);
    active_.clock = clock;
    active_.camera = hw::CameraModelOf(config_.sim);
    active_.wall_per_robot_s = config_.sim.time_scale > 0 ? 2.0 / config_.sim.time_scale : 0.0;
    sim_ = std::move(sim);
    map_ = map_id;
    SPDLOG_INFO("robot {}: simulated robot placed on map {} (detector {})", config_.id, map_id,
                config_.detector);
    return Status::Ok();
  }

  // The simulator's coin toss, or with detector opencv recognition in its rendered camera.
  Result<hw::Detector::Ptr> DetectorOf(const std::shared_ptr<hw::SimRobot>& sim,
                                       std::vector<vision::Surface> furniture,
                                       KindSupport& support) const {
    if (config_.detector != "opencv")
      return hw::Detector::Ptr(std::make_shared<hw::SimDetector>(sim));
    auto camera =
        std::make_shared<hw::SimCamera>(sim, furniture, support.Pictures(), config_.camera);
    return support.VisionDetector(config_.detector, std::move(camera), std::move(furniture));
  }

  RobotConfig config_;
  search::SearchRobot active_;
  std::shared_ptr<hw::SimRobot> sim_;  // the simulator behind active_, once placed
  std::string map_;                    // the map it is placed on
};

Status ParseKey(const std::string& key, const YAML::Node& value, const std::string& field,
                RobotConfig& config, bool& known) {
  return hw::ParseSimKey(key, value, field, config, known);
}

Status Check(const YAML::Node& entry, const RobotConfig&) {
  for (const char* key : {"speed_mps", "angular_rps"}) {
    if (entry[key]) {
      return Status::InvalidArgument(
          std::string(key) +
          ": a simulated robot moves at its simulator's max_linear_mps and max_angular_rps; set "
          "those");
    }
  }
  return hw::CheckSimEntry(entry);
}

std::unique_ptr<KindRobot> Build(const RobotConfig& config) {
  return std::make_unique<SimKindRobot>(config);
}

}  // namespace

const RobotKind& SimKind() {
  static constexpr RobotKind kind{"sim", "sim", "sim or opencv", false, ParseKey, Check, Build};
  return kind;
}

}  // namespace seekd::server
