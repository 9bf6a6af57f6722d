#pragma once
// The driver side of the robot driver protocol (proto/seekd/driver/v1/driver.proto): serves any
// RobotAdapter (and optionally its Detector) to seekd's `remote` adapter, and keeps the session
// rule: commands that move the robot need the live session, and when its heartbeats stop for
// the lease the robot is stopped and the running motion cancelled. seekd-sim-driver and
// seekd-ros1-driver are this service around their adapters.

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "seekd/core/clock.hpp"
#include "seekd/driver/v1/driver.grpc.pb.h"
#include "seekd/hw/camera.hpp"
#include "seekd/hw/detector.hpp"
#include "seekd/hw/robot_adapter.hpp"

namespace seekd::driver {

namespace pb = ::seekd::driver::v1;

struct DriverIdentity {
  std::string robot_id;
  std::string driver;                        // name and version, for seekd's log
  std::vector<pb::Capability> capabilities;  // PLACE_AT, DETECT, CAPTURE as the adapter has them
  double footprint_radius_m = 0.25;
  pb::CameraModel camera;
  double time_scale = 1;  // robot seconds per wall second (0: virtual time at no wall cost)
};

class DriverService final : public pb::RobotDriver::Service {
 public:
  // `detector` and `camera` may be null (no DETECT, no CAPTURE); `clock` is the robot's time.
  DriverService(DriverIdentity identity, hw::RobotAdapter::Ptr robot, hw::Detector::Ptr detector,
                Clock::Ptr clock, hw::Camera::Ptr camera = nullptr);
  ~DriverService() override;

  // Leases longer than this are cut to it: with the watcher's 20 ms the robot stops within
  // 1 s of the last heartbeat, as the protocol promises.
  static constexpr std::chrono::milliseconds kMaxLease{900};
  // The session id live now (empty when none), for tests.
  std::string session() const;
  // Calls served so far (heartbeats included).
  std::uint64_t calls() const { return calls_.load(); }

  grpc::Status Describe(grpc::ServerContext*, const pb::DescribeRequest*,
                        pb::DriverInfo* reply) override;
  grpc::Status StartSession(grpc::ServerContext*, const pb::StartSessionRequest* request,
                            pb::SessionReply* reply) override;
  grpc::Status Heartbeat(grpc::ServerContext*, const pb::HeartbeatRequest* request,
                         pb::HeartbeatReply* reply) override;
  grpc::Status GetPose(grpc::ServerContext*, const pb::GetPoseRequest*,
                       pb::PoseReply* reply) override;
  grpc::Status NavigateTo(grpc::ServerContext* context, const pb::NavigateToRequest* request,
                          pb::MotionReply* reply) override;
  grpc::Status Rotate(grpc::ServerContext* context, const pb::RotateRequest* request,
                      pb::MotionReply* reply) override;
  grpc::Status DriveStraight(grpc::ServerContext* context, const pb::DriveStraightRequest* request,
                             pb::MotionReply* reply) override;
  grpc::Status ApproachSurface(grpc::ServerContext* context,
                               const pb::ApproachSurfaceRequest* request,
                               pb::MotionReply* reply) override;
  grpc::Status ObstructionAhead(grpc::ServerContext* context,
                                const pb::ObstructionAheadRequest* request,
                                pb::ObstructionReply* reply) override;
  grpc::Status Stop(grpc::ServerContext*, const pb::StopRequest*, pb::MotionReply* reply) override;
  grpc::Status TiltCamera(grpc::ServerContext* context, const pb::TiltCameraRequest* request,
                          pb::MotionReply* reply) override;
  grpc::Status PlaceAt(grpc::ServerContext* context, const pb::PlaceAtRequest* request,
                       pb::MotionReply* reply) override;
  grpc::Status Detect(grpc::ServerContext* context, const pb::DetectRequest* request,
                      pb::DetectReply* reply) override;
  grpc::Status Capture(grpc::ServerContext* context, const pb::CaptureRequest*,
                       pb::Frame* reply) override;

 private:
  using Motion = std::function<Status(hw::Deadline, std::stop_token)>;
  // Runs one motion under the session rule: refused without the live session; cancelled (and
  // the robot stopped) when seekd cancels the call or the session lapses.
  grpc::Status RunMotion(grpc::ServerContext* context, const std::string& session, const char* what,
                         const Motion& motion, pb::MotionReply* reply);
  Status CheckSession(const std::string& session);
  bool Has(pb::Capability capability) const;
  void EndSession(const std::string& why);  // with mutex_ held
  void Watch(std::stop_token stop);

  DriverIdentity identity_;
  hw::RobotAdapter::Ptr robot_;
  hw::Detector::Ptr detector_;
  Clock::Ptr clock_;
  hw::Camera::Ptr camera_;

  mutable std::mutex mutex_;
  std::string session_;
  std::string session_client_;
  std::chrono::milliseconds lease_{0};
  std::chrono::steady_clock::time_point last_heartbeat_;
  // Running motions and their calls: stopped when the session ends or the call is cancelled.
  std::map<std::stop_source*, grpc::ServerContext*> motions_;
  std::condition_variable_any tick_;
  std::atomic<std::uint64_t> calls_{0};
  std::jthread watchdog_;
};

// Maps seekd's Status to gRPC's (they share google.rpc.Code's numbers).
grpc::Status ToGrpc(const Status& status);

}  // namespace seekd::driver
