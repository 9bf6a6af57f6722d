#include "robot_kinds.hpp"

#include <array>

namespace seekd::server {
namespace {

// The registered kinds, in the order an error message lists them.
std::array<const RobotKind*, 2> Kinds() { return {&SimKind(), &RemoteKind()}; }

}  // namespace

Result<const RobotKind*> KindOf(const std::string& robot_id, const std::string& adapter) {
  std::string known;
  for (const RobotKind* kind : Kinds()) {
    if (kind->name == adapter) return kind;
    known += (known.empty() ? "" : ", ") + std::string(kind->name);
  }
  return Status::InvalidArgument("robot '" + robot_id + "': unknown adapter type '" + adapter +
                                 "' (known: " + known + ")");
}

bool UsesCategories(const std::string& detector) {
  return detector == "category" || detector == "combined";
}

bool ReadsFrames(const std::string& detector) {
  return detector == "opencv" || UsesCategories(detector);
}

search::SearchRobot CommonParts(const RobotConfig& config) {
  search::SearchRobot out;
  out.id = config.id;
  out.call_timeout_s = config.call_timeout_s;
  out.pose_update_s = config.pose_updates_hz > 0 ? 1 / config.pose_updates_hz : 0;
  out.pace = config.pace;
  return out;
}

}  // namespace seekd::server
