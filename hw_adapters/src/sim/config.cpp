#include "seekd/hw/sim/config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "seekd/hw/config_values.hpp"

namespace seekd::hw {
namespace {

Status ParseObjects(const YAML::Node& v, const std::string& field, std::vector<SimObject>& out) {
  if (!v.IsSequence()) return Status::InvalidArgument(field + " must be a list of {object, xy}");
  for (const auto& o : v) {
    if (!o["object"] || !o["xy"] || !o["xy"].IsSequence() || o["xy"].size() != 2) {
      return Status::InvalidArgument(field + " entries need object and xy: [x, y]");
    }
    SimObject object{o["object"].as<std::string>(),
                     {o["xy"][0].as<double>(), o["xy"][1].as<double>()}};
    if (o["height_m"]) {
      double height = 0;
      SEEKD_RETURN_IF_ERROR(SetConfigNumber(height, o["height_m"], field + ".height_m", 0, 3));
      object.height_m = height;
    }
    out.push_back(std::move(object));
  }
  return Status::Ok();
}

// camera_pitch_deg: one pitch (a fixed camera) or [min, max] (a tilting head), degrees below
// the horizontal.
Status ParsePitchRange(const YAML::Node& v, const std::string& field, SimOptions& o) {
  double lo = 0, hi = 0;
  if (v.IsSequence() && v.size() == 2) {
    SEEKD_RETURN_IF_ERROR(SetConfigNumber(lo, v[0], field + "[0]", -30, 80));
    SEEKD_RETURN_IF_ERROR(SetConfigNumber(hi, v[1], field + "[1]", -30, 80));
  } else if (v.IsScalar()) {
    SEEKD_RETURN_IF_ERROR(SetConfigNumber(lo, v, field, -30, 80));
    hi = lo;
  } else {
    return Status::InvalidArgument(field + " must be a pitch in degrees or [min, max]");
  }
  if (hi < lo) return Status::InvalidArgument(field + ": [min, max] needs min <= max");
  o.camera_pitch_min_rad = lo * M_PI / 180;
  o.camera_pitch_max_rad = hi * M_PI / 180;
  return Status::Ok();
}

// The simulated camera of a robot with detector opencv.
Status ParseCamera(const YAML::Node& v, const std::string& field, SimCameraOptions& o) {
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
    SEEKD_RETURN_IF_ERROR(SetConfigNumber(*target, entry.second, field + "." + key, lo, hi));
  }
  o.pitch_rad = pitch_deg * M_PI / 180;
  return Status::Ok();
}

}  // namespace

Status ParseSimKey(const std::string& key, const YAML::Node& v, const std::string& field,
                   SimConfig& c, bool& known) {
  known = true;
  SimOptions& o = c.sim;
  if (key == "noise") {
    o.noise = v.as<bool>(false);
  } else if (key == "seed") {
    o.seed = v.as<std::uint64_t>(1);
  } else if (key == "camera_fov_deg") {
    double deg = 60;
    SEEKD_RETURN_IF_ERROR(SetConfigNumber(deg, v, field, 1, 360));
    o.camera_fov_rad = deg * M_PI / 180;
  } else if (key == "camera_vertical_fov_deg") {
    double deg = 47;
    SEEKD_RETURN_IF_ERROR(SetConfigNumber(deg, v, field, 1, 180));
    o.camera_vertical_fov_rad = deg * M_PI / 180;
  } else if (key == "camera_pitch_deg") {
    return ParsePitchRange(v, field, o);
  } else if (key == "start") {
    c.start.emplace();
    return ConfigPose(v, field, *c.start);
  } else if (key == "objects") {
    return ParseObjects(v, field, c.objects);
  } else if (key == "camera") {
    return ParseCamera(v, field, c.camera);
  } else if (key == "detection_curve") {
    return LoadDetectionCurve(v.as<std::string>(), o).WithPrefix(field);
  } else {
    const std::map<std::string, std::tuple<double*, double, double>> numbers = {
        {"time_scale", {&o.time_scale, 0, 1e6}},
        {"max_linear_mps", {&o.max_linear_mps, 0.01, 5}},
        {"max_angular_rps", {&o.max_angular_rps, 0.01, 10}},
        {"robot_radius_m", {&o.robot_radius_m, 0.05, 2}},
        {"camera_range_m", {&o.camera_range_m, 0.1, 20}},
        {"camera_height_m", {&o.camera_height_m, 0.1, 3}},
        {"tilt_rps", {&o.tilt_rps, 0.01, 10}},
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
    return SetConfigNumber(*target, v, field, lo, hi);
  }
  return Status::Ok();
}

Status CheckSimEntry(const YAML::Node& entry) {
  if (entry["detection_curve"] && entry["false_alarm_rate"]) {
    return Status::InvalidArgument(
        "detection_curve sets the false alarm rate too; drop false_alarm_rate");
  }
  return Status::Ok();
}

Status LoadDetectionCurve(const std::string& path, SimOptions& options) {
  std::ifstream in(path);
  const nlohmann::json root = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  const std::string where = "detection curve '" + path + "'";
  if (!in.is_open()) return Status::InvalidArgument(where + " cannot be read");
  const auto number = [](const nlohmann::json& j, const char* key) {
    return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : -1.0;
  };
  if (root.is_discarded() || !root.contains("curve") || !root["curve"].is_array() ||
      root["curve"].empty() || !(number(root, "false_alarm_rate") >= 0)) {
    return Status::InvalidArgument(where +
                                   " is not a curve with a false_alarm_rate (as "
                                   "seekd-lab --category-study writes)");
  }
  std::vector<DetectionPoint> curve;
  for (const auto& p : root["curve"]) {
    const DetectionPoint point{number(p, "width_share"), number(p, "probability")};
    const bool sorted = curve.empty() || point.width_share > curve.back().width_share;
    if (!(point.width_share > 0 && point.probability >= 0 && point.probability <= 1 && sorted)) {
      return Status::InvalidArgument(where +
                                     ": points need width_share > 0, increasing, and a "
                                     "probability in [0, 1]");
    }
    curve.push_back(point);
  }
  options.detection_curve = std::move(curve);
  options.false_alarm_rate = std::clamp(root["false_alarm_rate"].get<double>(), 0.0, 1.0);
  return Status::Ok();
}

}  // namespace seekd::hw
