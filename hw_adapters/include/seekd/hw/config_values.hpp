#pragma once
// Values of a robot's configuration entry (YAML), read with a message naming the field: the
// readers each adapter kind uses for its own keys.

#include <yaml-cpp/yaml.h>

#include <string>

#include "seekd/core/pose.hpp"
#include "seekd/core/status.hpp"

namespace seekd::hw {

// INVALID_ARGUMENT "<field> must be a number" or "... must lie in [lo, hi]".
[[nodiscard]] Result<double> ConfigNumber(const YAML::Node& node, const std::string& field,
                                          double lo, double hi);
// ConfigNumber into `target`, which is left alone on failure.
[[nodiscard]] Status SetConfigNumber(double& target, const YAML::Node& node,
                                     const std::string& field, double lo, double hi);
// [x, y] or [x, y, yaw].
[[nodiscard]] Status ConfigPose(const YAML::Node& node, const std::string& field, Pose2D& out);

}  // namespace seekd::hw
