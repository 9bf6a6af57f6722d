// seekd-ros1-driver: a ROS 1 robot (move_base, tf, cmd_vel, odometry, a laser scan, a camera)
// served over the robot driver protocol. Its settings are private ROS parameters, e.g.
//   seekd-ros1-driver _robot_id:=kitchen-bot _listen:=0.0.0.0:50061 _scan:=/base_scan
#include <spdlog/spdlog.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include "ros1_robot.hpp"
#include "seekd/driver/service.hpp"

namespace {

using seekd::ros1::Settings;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::shared_ptr<grpc::ServerCredentials> Credentials(const Settings& s) {
  if (s.tls_cert.empty()) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({Slurp(s.tls_key), Slurp(s.tls_cert)});
  return grpc::SslServerCredentials(ssl);
}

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
  // Signals are taken by one thread with sigwait; every other thread (ROS's too) has them
  // blocked.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  const Settings settings = seekd::ros1::StartRos(argc, argv);

  auto robot = std::make_shared<seekd::ros1::Ros1Robot>(settings.robot);
  seekd::driver::DriverService service(IdentityOf(settings), robot, nullptr,
                                       std::make_shared<seekd::ros1::RosClock>(), robot);
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(settings.listen, Credentials(settings), &port);
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.RegisterService(&service);
  auto server = builder.BuildAndStart();
  if (!server || port == 0) {
    spdlog::error("seekd-ros1-driver: cannot listen on {}", settings.listen);
    return 1;
  }
  spdlog::info("seekd-ros1-driver: robot {} listening on {} (port {}), move_base at {}",
               settings.robot_id, settings.listen, port, settings.robot.move_base);
  std::thread waiter([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    spdlog::info("seekd-ros1-driver received {}, stopping",
                 signal == SIGINT ? "SIGINT" : "SIGTERM");
    (void)robot->Stop();
    server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  });
  server->Wait();
  waiter.join();
  seekd::ros1::StopRos();
  return 0;
}
