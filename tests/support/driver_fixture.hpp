#pragma once
// A robot driver on a loopback port: the protocol's server side (DriverService) around any
// adapter, which a test can stop and start again on the same port, as a driver that crashes and
// restarts would.

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "seekd/driver/service.hpp"

namespace seekd::testing {

class LoopbackDriver {
 public:
  LoopbackDriver(driver::DriverIdentity identity, hw::RobotAdapter::Ptr robot,
                 hw::Detector::Ptr detector, Clock::Ptr clock, hw::Camera::Ptr camera = nullptr)
      : identity_(std::move(identity)),
        robot_(std::move(robot)),
        detector_(std::move(detector)),
        clock_(std::move(clock)),
        camera_(std::move(camera)) {
    Start();
  }
  ~LoopbackDriver() { Stop(); }

  // Serves on the port it had before (a free one the first time), optionally on a new clock.
  void Start(Clock::Ptr clock = nullptr) {
    if (clock) clock_ = std::move(clock);
    service_ =
        std::make_unique<driver::DriverService>(identity_, robot_, detector_, clock_, camera_);
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:" + std::to_string(port_),
                             grpc::InsecureServerCredentials(), &port_);
    builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
    builder.RegisterService(service_.get());
    server_ = builder.BuildAndStart();
    ASSERT_TRUE(server_ && port_ != 0) << "cannot serve the driver";
  }
  // Goes away at once, cutting calls in flight (a crashed driver).
  void Stop() {
    if (!server_) return;
    server_->Shutdown(std::chrono::system_clock::now());
    server_.reset();
    service_.reset();
  }

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  driver::DriverService& service() { return *service_; }

 private:
  driver::DriverIdentity identity_;
  hw::RobotAdapter::Ptr robot_;
  hw::Detector::Ptr detector_;
  Clock::Ptr clock_;
  hw::Camera::Ptr camera_;
  int port_ = 0;
  std::unique_ptr<driver::DriverService> service_;
  std::unique_ptr<grpc::Server> server_;
};

inline driver::DriverIdentity MockIdentity(std::string robot_id = "robot-1") {
  driver::DriverIdentity id;
  id.robot_id = std::move(robot_id);
  id.driver = "test driver";
  id.capabilities = {driver::pb::DETECT};
  id.time_scale = 1;
  return id;
}

}  // namespace seekd::testing
