// seekd-sim-driver: the simulated robot served over the robot driver protocol, so that seekd
// drives it as it would drive a real robot (`adapter: remote`).
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "seekd/core/names.hpp"
#include "seekd/driver/serve.hpp"
#include "seekd/driver/service.hpp"
#include "seekd/driver/sim_world.hpp"
#include "seekd/hw/sim/camera.hpp"
#include "seekd/hw/sim/config.hpp"

namespace {

// The robot this driver serves: an `adapter: sim` entry of seekd.yaml's `robots:`.
struct SimRobotEntry : seekd::hw::SimConfig {
  std::string id;
};

struct Flags {
  std::string listen = "127.0.0.1:50061";
  std::string map, furniture, robot_file, id, tls_cert, tls_key, pictures, log_level = "info";
};

// A camera that renders what the robot sees, the objects shown as DIR/<object>.jpg (or .png).
seekd::hw::Camera::Ptr CameraFor(const Flags& f, const SimRobotEntry& robot,
                                 std::shared_ptr<seekd::hw::SimRobot> sim,
                                 const std::vector<seekd::maps::Polygon>& furniture,
                                 const std::vector<double>& heights) {
  std::vector<seekd::vision::Surface> surfaces;
  for (size_t i = 0; i < furniture.size(); ++i) surfaces.push_back({furniture[i], heights[i]});
  auto pictures = std::make_shared<std::map<std::string, cv::Mat>>();
  for (const auto& o : robot.objects) {
    for (const char* ext : {".jpg", ".png"}) {
      cv::Mat grey = cv::imread(f.pictures + "/" + o.name + ext, cv::IMREAD_GRAYSCALE);
      if (grey.empty()) continue;
      (*pictures)[o.name] = grey;
      break;
    }
    if (!pictures->count(o.name)) SPDLOG_WARN("no picture of {} in {}", o.name, f.pictures);
  }
  return std::make_shared<seekd::hw::SimCamera>(
      std::move(sim), surfaces,
      [pictures](const std::string& object) {
        auto it = pictures->find(object);
        return it == pictures->end() ? cv::Mat() : it->second;
      },
      robot.camera);
}

// The robot file's keys into `robot`: the simulator's own; the keys seekd's entry takes for
// every kind of robot (detector, call_timeout_s, pose_updates_hz) mean nothing here.
seekd::Status ReadKeys(const YAML::Node& entry, SimRobotEntry& robot) {
  const std::string where = "robot '" + robot.id + "'";
  for (const auto& item : entry) {
    const std::string key = item.first.as<std::string>();
    if (key == "id" || key == "detector" || key == "call_timeout_s" || key == "pose_updates_hz")
      continue;
    if (key == "adapter") {
      if (item.second.as<std::string>() != "sim")
        return seekd::Status::InvalidArgument(where + ": adapter must be sim");
      continue;
    }
    bool known = true;
    SEEKD_RETURN_IF_ERROR(
        seekd::hw::ParseSimKey(key, item.second, where + ": " + key, robot, known));
    if (!known) {
      return seekd::Status::InvalidArgument(where + ": unknown key '" + key + "' for adapter sim");
    }
  }
  return seekd::hw::CheckSimEntry(entry).WithPrefix(where);
}

// The robot file holds one entry of seekd.yaml's `robots:` list (adapter sim is assumed).
seekd::Result<SimRobotEntry> ReadRobot(const Flags& f) {
  YAML::Node entry = YAML::Node(YAML::NodeType::Map);
  if (!f.robot_file.empty()) {
    try {
      entry = YAML::LoadFile(f.robot_file);
    } catch (const YAML::Exception& e) {
      return seekd::Status::InvalidArgument(f.robot_file + ": " + e.what());
    }
    if (!entry.IsMap()) return seekd::Status::InvalidArgument(f.robot_file + " must be a mapping");
  }
  SimRobotEntry robot;
  robot.id = !f.id.empty() ? f.id : entry["id"] ? entry["id"].as<std::string>() : "sim";
  SEEKD_RETURN_IF_ERROR(seekd::ValidateDisplayName(robot.id, "robot id"));
  SEEKD_RETURN_IF_ERROR(ReadKeys(entry, robot));
  return robot;
}

seekd::driver::DriverIdentity IdentityOf(const SimRobotEntry& robot) {
  seekd::driver::DriverIdentity id;
  id.robot_id = robot.id;
  id.driver = "seekd-sim-driver 0.1.0";
  id.capabilities = {seekd::driver::pb::PLACE_AT, seekd::driver::pb::DETECT};
  id.footprint_radius_m = robot.sim.robot_radius_m;
  id.camera.set_horizontal_fov_rad(robot.sim.camera_fov_rad);
  id.camera.set_range_m(robot.sim.camera_range_m);
  id.camera.set_mount_height_m(robot.sim.camera_height_m);
  id.camera.set_pitch_min_rad(robot.sim.camera_pitch_min_rad);
  id.camera.set_pitch_max_rad(robot.sim.camera_pitch_max_rad);
  id.camera.set_vertical_fov_rad(robot.sim.camera_vertical_fov_rad);
  if (robot.sim.camera_pitch_max_rad > robot.sim.camera_pitch_min_rad) {
    id.capabilities.push_back(seekd::driver::pb::TILT_CAMERA);
  }
  id.time_scale = robot.sim.time_scale;
  return id;
}

int Serve(const Flags& f) {
  auto robot = ReadRobot(f);
  if (!robot.ok()) {
    std::cerr << "seekd-sim-driver: " << robot.status().message() << "\n";
    return 2;
  }
  std::vector<double> heights;
  auto world = seekd::driver::LoadSimWorld(f.map, f.furniture, robot->objects, &heights);
  if (!world.ok()) {
    std::cerr << "seekd-sim-driver: " << world.status().message() << "\n";
    return 2;
  }
  auto clock = std::make_shared<seekd::VirtualClock>();
  const std::vector<seekd::maps::Polygon> furniture = world->furniture;
  auto sim = std::make_shared<seekd::hw::SimRobot>(std::move(world).value(), robot->sim,
                                                   robot->start.value_or(seekd::Pose2D{}), clock);
  seekd::driver::DriverIdentity identity = IdentityOf(*robot);
  seekd::hw::Camera::Ptr camera;
  if (!f.pictures.empty()) {
    camera = CameraFor(f, *robot, sim, furniture, heights);
    identity.capabilities.push_back(seekd::driver::pb::CAPTURE);
  }
  seekd::driver::DriverService service(identity, sim, std::make_shared<seekd::hw::SimDetector>(sim),
                                       clock, camera);
  return seekd::driver::ServeUntilSignalled(service, *sim, "seekd-sim-driver", robot->id, f.listen,
                                            f.tls_cert, f.tls_key);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"seekd-sim-driver: the simulated robot over the robot driver protocol"};
  Flags f;
  app.add_option("--listen", f.listen, "host:port to serve on (port 0 picks a free one)")
      ->capture_default_str();
  app.add_option("--map", f.map, "ROS map_server YAML of the home (its image beside it)")
      ->required();
  app.add_option("--furniture", f.furniture,
                 "GeoJSON of the furniture (seekd's location format); objects on it are seen "
                 "over it");
  app.add_option("--robot", f.robot_file,
                 "YAML with the robot's options: the keys of an `adapter: sim` entry in "
                 "seekd.yaml (id, start, objects, noise, seed, time_scale, ...)");
  app.add_option("--id", f.id, "Robot id (overrides the file's; default sim)");
  app.add_option("--pictures", f.pictures,
                 "Folder with a picture of each object (<object>.jpg or .png): the driver then "
                 "also serves Capture, frames its simulated camera renders (for seekd's "
                 "`detector: opencv`), e.g. data/images/objects");
  app.add_option("--tls-cert", f.tls_cert, "Certificate chain to serve TLS with (PEM)");
  app.add_option("--tls-key", f.tls_key, "Its private key (PEM)");
  app.add_option("--log-level", f.log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
  seekd::driver::BlockStopSignals();  // before any thread starts
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(f.log_level));
  return Serve(f);
}
