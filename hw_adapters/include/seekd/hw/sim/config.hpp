#pragma once
// An `adapter: sim` robot as a configuration entry declares it (an entry of seekd.yaml's
// `robots:`, or seekd-sim-driver's --robot file), and the simulator's reader of its own keys.

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "seekd/hw/sim/camera.hpp"
#include "seekd/hw/sim/robot.hpp"

namespace seekd::hw {

struct SimConfig {
  SimOptions sim;
  std::optional<Pose2D> start;     // where the simulated robot is put on a new map
  std::vector<SimObject> objects;  // the simulator's ground truth
  SimCameraOptions camera;         // the simulated camera, for detector opencv
};

// One key of the entry into `config`: noise, seed, start, objects, camera, detection_curve and
// the numbers (time_scale, max_linear_mps, ...). `known` is false for a key the simulator does
// not take. INVALID_ARGUMENT naming `field` for a bad value.
[[nodiscard]] Status ParseSimKey(const std::string& key, const YAML::Node& value,
                                 const std::string& field, SimConfig& config, bool& known);

// What the keys of `entry` must satisfy together. INVALID_ARGUMENT otherwise.
[[nodiscard]] Status CheckSimEntry(const YAML::Node& entry);

// Reads a measured detector's curve (the category-detector.json that seekd-lab
// --category-study writes; data/category-detector.json is one) into the simulator's
// detection_curve and false_alarm_rate. INVALID_ARGUMENT naming the file when it cannot be read
// or is not such a curve.
[[nodiscard]] Status LoadDetectionCurve(const std::string& path, SimOptions& options);

}  // namespace seekd::hw
