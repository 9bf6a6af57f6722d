#include "seekd/hw/config_values.hpp"

#include <cmath>

namespace seekd::hw {

Result<double> ConfigNumber(const YAML::Node& node, const std::string& field, double lo,
                            double hi) {
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    return Status::InvalidArgument(field + " must be a number");
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    return Status::InvalidArgument(field + " must lie in [" + std::to_string(lo) + ", " +
                                   std::to_string(hi) + "]");
  }
  return v;
}

Status SetConfigNumber(double& target, const YAML::Node& node, const std::string& field, double lo,
                       double hi) {
  SEEKD_ASSIGN_OR_RETURN(target, ConfigNumber(node, field, lo, hi));
  return Status::Ok();
}

Status ConfigPose(const YAML::Node& node, const std::string& field, Pose2D& out) {
  if (!node.IsSequence() || node.size() < 2)
    return Status::InvalidArgument(field + " must be [x, y, yaw]");
  out.x = node[0].as<double>();
  out.y = node[1].as<double>();
  out.yaw = node.size() > 2 ? node[2].as<double>() : 0.0;
  return Status::Ok();
}

}  // namespace seekd::hw
