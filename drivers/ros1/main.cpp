// seekd-ros1-driver: a ROS 1 robot (move_base, tf, cmd_vel, odometry, a laser scan, a camera)
// served over the robot driver protocol. Its settings are private ROS parameters, e.g.
//   seekd-ros1-driver _robot_id:=kitchen-bot _listen:=0.0.0.0:50061 _scan:=/base_scan
// and, for furniture with levels, its fixed camera in 3D: _camera_height_m:=1.2
// _camera_pitch_deg:=25
#include <spdlog/spdlog.h>

#include <cmath>

#include "ros1_robot.hpp"
#include "seekd/driver/serve.hpp"
#include "seekd/driver/service.hpp"

namespace {

using seekd::ros1::Settings;

seekd::driver::DriverIdentity IdentityOf(const Settings& s) {
  seekd::driver::DriverIdentity id;
  id.robot_id = s.robot_id;
  id.driver = "seekd-ros1-driver 0.1.0 (move_base)";
  id.capabilities = {seekd::driver::pb::CAPTURE};
  id.footprint_radius_m = s.robot.footprint_radius_m;
  id.time_scale = 1;
  const seekd::ros1::CameraSettings& c = s.camera;
  id.camera.set_horizontal_fov_rad(c.horizontal_fov_deg * M_PI / 180);
  id.camera.set_range_m(c.range_m);
  if (c.height_m > 0) {  // a fixed camera in 3D: seekd searches shelves level by level
    id.camera.set_mount_height_m(c.height_m);
    id.camera.set_pitch_min_rad(c.pitch_deg * M_PI / 180);
    id.camera.set_pitch_max_rad(c.pitch_deg * M_PI / 180);
    id.camera.set_vertical_fov_rad(c.vertical_fov_deg * M_PI / 180);
  }
  return id;
}

}  // namespace

int main(int argc, char** argv) {
  seekd::driver::BlockStopSignals();  // before ROS starts its threads
  const Settings settings = seekd::ros1::StartRos(argc, argv);

  auto robot = std::make_shared<seekd::ros1::Ros1Robot>(settings.robot);
  seekd::driver::DriverService service(IdentityOf(settings), robot, nullptr,
                                       std::make_shared<seekd::ros1::RosClock>(), robot);
  SPDLOG_INFO("seekd-ros1-driver: move_base at {}", settings.robot.move_base);
  const int code =
      seekd::driver::ServeUntilSignalled(service, *robot, "seekd-ros1-driver", settings.robot_id,
                                         settings.listen, settings.tls_cert, settings.tls_key);
  seekd::ros1::StopRos();
  return code;
}
