// seekd-ros1-driver: a ROS 1 robot (move_base, tf, cmd_vel, odometry, a laser scan, a camera)
// served over the robot driver protocol. Its settings are private ROS parameters, e.g.
//   seekd-ros1-driver _robot_id:=kitchen-bot _listen:=0.0.0.0:50061 _scan:=/base_scan
#include <spdlog/spdlog.h>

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
  return id;
}

}  // namespace

int main(int argc, char** argv) {
  seekd::driver::BlockStopSignals();  // before ROS starts its threads
  const Settings settings = seekd::ros1::StartRos(argc, argv);

  auto robot = std::make_shared<seekd::ros1::Ros1Robot>(settings.robot);
  seekd::driver::DriverService service(IdentityOf(settings), robot, nullptr,
                                       std::make_shared<seekd::ros1::RosClock>(), robot);
  spdlog::info("seekd-ros1-driver: move_base at {}", settings.robot.move_base);
  const int code =
      seekd::driver::ServeUntilSignalled(service, *robot, "seekd-ros1-driver", settings.robot_id,
                                         settings.listen, settings.tls_cert, settings.tls_key);
  seekd::ros1::StopRos();
  return code;
}
