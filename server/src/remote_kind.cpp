// adapter: remote — a robot behind a driver process, reached over the robot driver protocol. It
// connects once, in the background, and is UNAVAILABLE until its driver answers.

#include <spdlog/spdlog.h>

#include "robot_kinds.hpp"
#include "seekd/hw/guarded.hpp"
#include "seekd/hw/remote.hpp"
#include "seekd/hw/remote_config.hpp"

namespace seekd::server {
namespace {

class RemoteKindRobot final : public KindRobot {
 public:
  explicit RemoteKindRobot(const RobotConfig& config)
      : detector_(config.detector),
        remote_(std::make_shared<hw::RemoteRobot>(config.remote)),
        active_(CommonParts(config)) {
    active_.robot = std::make_shared<hw::GuardedRobot>(remote_);
    active_.detector =
        std::make_shared<hw::GuardedDetector>(std::make_shared<hw::RemoteDetector>(remote_));
    active_.clock = remote_->clock();
    active_.reconnect_wait_s = config.remote.reconnect_wait_s;
    const auto wait =
        std::chrono::milliseconds(static_cast<long>(config.remote.reconnect_wait_s * 1000));
    active_.await_driver = [remote = remote_, wait](std::stop_token stop) {
      return remote->WaitReady(wait, stop);
    };
    SPDLOG_INFO("robot {}: driven through the driver at {}", config.id, config.remote.address);
  }

  Status Health() override { return remote_->Health(); }

  Result<search::SearchRobot> ForMap(const std::string& map_id, KindSupport& support) override {
    if (Status health = remote_->Health(); !health.ok()) {
      return Status::Unavailable("robot '" + active_.id + "' is unavailable: " + health.message());
    }
    const auto info = remote_->info();
    const double scale = info ? info->time_scale : 1.0;
    active_.wall_per_robot_s = scale > 0 ? 2.0 / scale : 0.0;
    active_.camera = info ? info->camera : std::nullopt;
    if (ReadsFrames(detector_) && map_ != map_id) {
      SEEKD_RETURN_IF_ERROR(SeeFramesOn(map_id, support).WithPrefix("robot '" + active_.id + "'"));
    }
    return active_;
  }

  hw::RobotAdapter::Ptr Robot() override { return active_.robot; }
  const search::SearchRobot& Parts() const override { return active_; }

 private:
  // seekd's own detector on the driver's camera frames, placing what it sees on the map's
  // furniture.
  Status SeeFramesOn(const std::string& map_id, KindSupport& support) {
    SEEKD_ASSIGN_OR_RETURN(auto furniture, support.FurnitureOf(map_id));
    SEEKD_ASSIGN_OR_RETURN(
        auto detector,
        support.VisionDetector(detector_, std::make_shared<hw::RemoteCamera>(remote_),
                               std::move(furniture.surfaces)));
    active_.detector = std::make_shared<hw::GuardedDetector>(std::move(detector));
    map_ = map_id;
    return Status::Ok();
  }

  std::string detector_;
  std::shared_ptr<hw::RemoteRobot> remote_;
  search::SearchRobot active_;
  std::string map_;  // the map whose furniture the detector places sightings on
};

Status ParseKey(const std::string& key, const YAML::Node& value, const std::string& field,
                RobotConfig& config, bool& known) {
  return hw::ParseRemoteKey(key, value, field, config.remote, known);
}

Status Check(const YAML::Node&, const RobotConfig& config) {
  return hw::CheckRemoteOptions(config.remote);
}

std::unique_ptr<KindRobot> Build(const RobotConfig& config) {
  return std::make_unique<RemoteKindRobot>(config);
}

}  // namespace

const RobotKind& RemoteKind() {
  static constexpr RobotKind kind{
      "remote", "driver", "driver, opencv, category or combined", true, ParseKey, Check, Build};
  return kind;
}

}  // namespace seekd::server
