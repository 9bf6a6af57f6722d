#pragma once
// The `remote` adapter: a robot driven through a driver process that serves the robot driver
// protocol (proto/seekd/driver/v1/driver.proto). It keeps one session with the driver alive by
// heartbeats from its own thread, reconnecting with backoff when the driver goes away, and it
// refuses a driver that reports another robot id. Every call carries its deadline to the
// driver; a cancelled navigation is cancelled there too. Robot time is the driver's clock, as
// its replies carry it.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "seekd/core/clock.hpp"
#include "seekd/hw/camera.hpp"
#include "seekd/hw/detector.hpp"
#include "seekd/hw/robot_adapter.hpp"
#include "seekd/maps/visibility.hpp"

namespace seekd::hw {

struct RemoteOptions {
  std::string robot_id;  // the id the driver must report
  std::string address;   // host:port
  // TLS: all empty for plaintext (loopback or a trusted link only).
  std::string tls_ca_pem;    // the CA that signed the driver's certificate
  std::string tls_cert_pem;  // seekd's client certificate, when the driver asks for one
  std::string tls_key_pem;
  std::string tls_server_name;   // overrides the name checked in the driver's certificate
  double connect_timeout_s = 2;  // per connection attempt (Describe and StartSession)
  double lease_s = 0.5;          // the session lease asked of the driver (it grants < 1 s)
  double backoff_min_s = 0.2;    // reconnect backoff, doubled after each failed attempt
  double backoff_max_s = 2;
  std::string client_name = "seekd";  // told to the driver when a session starts
  // How long a search waits for a lost driver to come back before the step fails.
  double reconnect_wait_s = 10;
};

// What seekd knows of the driver once connected.
struct RemoteInfo {
  std::string driver;
  bool place_at = false;
  bool detect = false;
  bool capture = false;
  bool tilt_camera = false;
  double footprint_radius_m = 0;
  double time_scale = 1;
  // The camera in 3D as the driver describes it; nothing when it gives no mount height.
  std::optional<maps::CameraModel> camera{};
};

class RemoteRobot final : public RobotAdapter, public Placeable {
 public:
  // Starts connecting at once (in the background); Health() says how that went.
  explicit RemoteRobot(RemoteOptions options);
  ~RemoteRobot() override;

  // OK while a session is live; otherwise UNAVAILABLE (or FAILED_PRECONDITION for a driver of
  // another robot) with the reason.
  Status Health() const;
  // Waits up to `timeout` for a live session (or until `stop`); returns Health() then.
  Status WaitReady(std::chrono::milliseconds timeout, std::stop_token stop = {}) const;
  std::optional<RemoteInfo> info() const;
  // The robot's clock as the driver last reported it.
  Clock::Ptr clock() const;
  // Looks with the driver's own detector (its DETECT capability); RemoteDetector wraps it.
  Result<std::vector<Detection>> Detect(const std::vector<std::string>& targets, double budget_s,
                                        Deadline deadline);
  // One frame from the driver's camera (its CAPTURE capability): FAILED_PRECONDITION when it
  // has none, INTERNAL for a frame without data or with impossible intrinsics.
  Result<CameraFrame> Capture(Deadline deadline);
  // Sessions started so far (a reconnect starts a new one).
  int sessions() const { return sessions_.load(); }

  Result<Pose2D> GetPose(Deadline deadline) override;
  Status NavigateTo(const Pose2D& goal, Deadline deadline, std::stop_token stop) override;
  Status Rotate(double angle_rad, Deadline deadline) override;
  Status DriveStraight(double distance_m, Deadline deadline) override;
  Status ApproachSurface(double distance_m, Deadline deadline) override;
  Result<bool> ObstructionAhead(double range_m, Deadline deadline) override;
  Status Stop() override;
  // The head's tilt, while the driver says TILT_CAMERA; UNIMPLEMENTED otherwise.
  Status TiltCamera(double pitch_rad, Deadline deadline) override;
  // Placeable while the driver says PLACE_AT (or has not yet said what it can do: PlaceAt then
  // asks it, and is UNIMPLEMENTED if it cannot).
  Placeable* placeable() override;
  Status PlaceAt(const Pose2D& pose, Deadline deadline) override;

  struct Link;  // the channel and stub (remote.cpp)

 private:
  class RemoteClock;
  void Keep(std::stop_token stop);
  Status Connect();
  Status Beat();
  // The live session's id, or UNAVAILABLE with the reason the driver is not there.
  Result<std::string> Session() const;
  void Lost(const std::string& session, const Status& why);
  Status Settle(const std::string& session, Status outcome, double robot_time_s);

  RemoteOptions options_;
  std::unique_ptr<Link> link_;
  std::shared_ptr<RemoteClock> clock_;
  mutable std::mutex mutex_;
  mutable std::condition_variable_any changed_;
  std::string session_;
  std::string last_session_;  // resumed on reconnect when the driver still has it
  Status health_;
  std::optional<RemoteInfo> info_;
  std::atomic<int> sessions_{0};
  std::jthread keeper_;
};

class RemoteCamera final : public Camera {
 public:
  explicit RemoteCamera(std::shared_ptr<RemoteRobot> robot) : robot_(std::move(robot)) {}
  Result<CameraFrame> Capture(Deadline deadline) override { return robot_->Capture(deadline); }

 private:
  std::shared_ptr<RemoteRobot> robot_;
};

class RemoteDetector final : public Detector {
 public:
  explicit RemoteDetector(std::shared_ptr<RemoteRobot> robot) : robot_(std::move(robot)) {}
  Result<std::vector<Detection>> Detect(const std::vector<std::string>& targets, double budget_s,
                                        Deadline deadline) override {
    return robot_->Detect(targets, budget_s, deadline);
  }

 private:
  std::shared_ptr<RemoteRobot> robot_;
};

}  // namespace seekd::hw
