#include "robot_kinds.hpp"

#include <array>

namespace seekd::server {
namespace {

// The registered kinds, in the order an error message lists them.
std::array<const RobotKind*, 2> Kinds() { return {&SimKind(), &RemoteKind()}; }

}  // namespace

const RobotKind* FindKind(std::string_view name) {
  for (const RobotKind* kind : Kinds()) {
    if (kind->name == name) return kind;
  }
  return nullptr;
}

std::string KnownKinds() {
  std::string out;
  for (const RobotKind* kind : Kinds()) {
    if (!out.empty()) out += ", ";
    out += kind->name;
  }
  return out;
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
  return out;
}

}  // namespace seekd::server
