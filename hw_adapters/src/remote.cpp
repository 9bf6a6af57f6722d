#include "seekd/hw/remote.hpp"

#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <functional>

#include "seekd/driver/v1/driver.grpc.pb.h"

namespace seekd::hw {

namespace pb = ::seekd::driver::v1;

namespace {

using std::chrono::steady_clock;

// The camera in 3D as a driver describes it: nothing without a mount height, or (with a
// warning) when its numbers cannot be a camera's.
std::optional<maps::CameraModel> CameraModelOf(const pb::CameraModel& c, const std::string& robot) {
  if (c.mount_height_m() == 0) return std::nullopt;
  const bool sane = c.mount_height_m() > 0 && c.mount_height_m() <= 3 &&
                    c.pitch_min_rad() <= c.pitch_max_rad() && c.pitch_min_rad() >= -M_PI / 2 &&
                    c.pitch_max_rad() <= M_PI / 2 && c.vertical_fov_rad() > 0 &&
                    c.vertical_fov_rad() < M_PI && c.horizontal_fov_rad() > 0 && c.range_m() > 0;
  if (!sane) {
    SPDLOG_WARN(
        "robot {}: the driver's camera model is impossible (mount {} m, pitch {} to {} "
        "rad, fields of view {} and {} rad, range {} m); furniture with levels is "
        "looked at as one surface",
        robot, c.mount_height_m(), c.pitch_min_rad(), c.pitch_max_rad(), c.horizontal_fov_rad(),
        c.vertical_fov_rad(), c.range_m());
    return std::nullopt;
  }
  maps::CameraModel camera;
  camera.mount_height_m = c.mount_height_m();
  camera.pitch_min_rad = c.pitch_min_rad();
  camera.pitch_max_rad = c.pitch_max_rad();
  camera.horizontal_fov_rad = c.horizontal_fov_rad();
  camera.vertical_fov_rad = c.vertical_fov_rad();
  camera.range_m = c.range_m();
  return camera;
}

std::chrono::system_clock::time_point WallOf(Deadline deadline) {
  return std::chrono::system_clock::now() +
         std::chrono::duration_cast<std::chrono::system_clock::duration>(deadline -
                                                                         steady_clock::now());
}

Deadline In(double seconds) {
  return steady_clock::now() +
         std::chrono::duration_cast<steady_clock::duration>(std::chrono::duration<double>(seconds));
}

std::shared_ptr<grpc::ChannelCredentials> CredentialsOf(const RemoteOptions& o) {
  if (o.tls_ca_pem.empty() && o.tls_cert_pem.empty()) return grpc::InsecureChannelCredentials();
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = o.tls_ca_pem;
  ssl.pem_cert_chain = o.tls_cert_pem;
  ssl.pem_private_key = o.tls_key_pem;
  return grpc::SslCredentials(ssl);
}

pb::Pose2D ToPb(const Pose2D& p) {
  pb::Pose2D out;
  out.set_x(p.x);
  out.set_y(p.y);
  out.set_yaw(p.yaw);
  return out;
}

}  // namespace

// The robot's clock, as the driver's replies report it. It never goes back: a driver that
// restarts with its clock at zero (a simulator) is rebased when its new session starts, so that
// robot time goes on from where it was.
class RemoteRobot::RemoteClock final : public Clock {
 public:
  double NowS() const override {
    std::scoped_lock lock(mutex_);
    return now_s_;
  }
  void Observe(double driver_s) {
    std::scoped_lock lock(mutex_);
    now_s_ = std::max(now_s_, driver_s + offset_s_);
    last_driver_s_ = std::max(last_driver_s_, driver_s);
  }
  // The first time of a new session: a driver clock behind the last one seen restarted.
  void Rebase(double driver_s) {
    std::scoped_lock lock(mutex_);
    if (driver_s < last_driver_s_) offset_s_ = now_s_ - driver_s;
    last_driver_s_ = driver_s;
    now_s_ = std::max(now_s_, driver_s + offset_s_);
  }

 private:
  mutable std::mutex mutex_;
  double now_s_ = 0, offset_s_ = 0, last_driver_s_ = 0;
};

struct RemoteRobot::Link {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<pb::RobotDriver::Stub> stub;

  // One unary call with `deadline`, cancelled when `stop` is requested. The driver's status
  // comes back with what was asked and of whom in its message.
  template <typename Request, typename Reply>
  Status Call(grpc::Status (pb::RobotDriver::Stub::*method)(grpc::ClientContext*, const Request&,
                                                            Reply*),
              const Request& request, Reply* reply, Deadline deadline, const char* what,
              const std::string& address, std::stop_token stop = {}) {
    grpc::ClientContext context;
    context.set_deadline(WallOf(deadline));
    std::optional<std::stop_callback<std::function<void()>>> cancel;
    if (stop.stop_possible()) cancel.emplace(stop, [&context] { context.TryCancel(); });
    const grpc::Status s = (stub.get()->*method)(&context, request, reply);
    if (s.ok()) return Status::Ok();
    const auto code = static_cast<StatusCode>(static_cast<int>(s.error_code()));
    if (code == StatusCode::kDeadlineExceeded) {
      return Status(code, "driver at " + address + " did not answer " + what + " in time");
    }
    if (code == StatusCode::kCancelled && stop.stop_requested()) {
      return Status(code, std::string(what) + " cancelled");
    }
    if (code == StatusCode::kUnavailable && s.error_message().find("failed to connect") == 0) {
      // gRPC's "failed to connect to all addresses; last error: ...: Connection refused"
      const std::string& m = s.error_message();
      return Status(code, "driver at " + address + " is not reachable (" +
                              m.substr(m.rfind(": ") == std::string::npos ? 0 : m.rfind(": ") + 2) +
                              ")");
    }
    return Status(code, "driver at " + address + ": " + what + ": " + s.error_message());
  }
};

RemoteRobot::RemoteRobot(RemoteOptions options)
    : options_(std::move(options)),
      link_(std::make_unique<Link>()),
      clock_(std::make_shared<RemoteClock>()),
      health_(Status::Unavailable("driver at " + options_.address + " not connected yet")) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS,
              static_cast<int>(options_.backoff_min_s * 1000));
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, static_cast<int>(options_.backoff_min_s * 1000));
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, static_cast<int>(options_.backoff_max_s * 1000));
  if (!options_.tls_server_name.empty()) {
    args.SetSslTargetNameOverride(options_.tls_server_name);
  }
  link_->channel = grpc::CreateCustomChannel(options_.address, CredentialsOf(options_), args);
  link_->stub = pb::RobotDriver::NewStub(link_->channel);
  keeper_ = std::jthread([this](std::stop_token stop) { Keep(stop); });
}

RemoteRobot::~RemoteRobot() {
  keeper_.request_stop();
  if (keeper_.joinable()) keeper_.join();
}

Clock::Ptr RemoteRobot::clock() const { return clock_; }

Status RemoteRobot::Health() const {
  std::scoped_lock lock(mutex_);
  return health_;
}

Status RemoteRobot::WaitReady(std::chrono::milliseconds timeout, std::stop_token stop) const {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, stop, timeout, [&] { return health_.ok(); });
  return health_;
}

std::optional<RemoteInfo> RemoteRobot::info() const {
  std::scoped_lock lock(mutex_);
  return info_;
}

// Connects, then heartbeats every quarter lease; a failed heartbeat or a lost driver starts
// over after a backoff that doubles up to backoff_max_s.
void RemoteRobot::Keep(std::stop_token stop) {
  double backoff_s = options_.backoff_min_s;
  const auto beat = std::chrono::duration<double>(options_.lease_s / 4);
  while (!stop.stop_requested()) {
    if (!Session().ok()) {
      if (Status s = Connect(); !s.ok()) {
        std::unique_lock lock(mutex_);
        if (health_.message() != s.message()) {
          SPDLOG_WARN("robot {}: {}", options_.robot_id, s.message());
        }
        health_ = s;
        changed_.notify_all();
        changed_.wait_for(lock, stop, std::chrono::duration<double>(backoff_s),
                          [] { return false; });
        backoff_s = std::min(2 * backoff_s, options_.backoff_max_s);
        continue;
      }
      backoff_s = options_.backoff_min_s;
    }
    {
      std::unique_lock lock(mutex_);
      changed_.wait_for(lock, stop, beat, [] { return false; });
    }
    if (stop.stop_requested()) break;
    if (auto session = Session(); session.ok()) {
      if (Status s = Beat(); !s.ok()) Lost(*session, s);
    }
  }
}

Status RemoteRobot::Connect() {
  pb::DriverInfo described;
  SEEKD_RETURN_IF_ERROR(link_->Call(&pb::RobotDriver::Stub::Describe, pb::DescribeRequest(),
                                    &described, In(options_.connect_timeout_s), "Describe",
                                    options_.address));
  if (described.robot_id() != options_.robot_id) {
    return Status::FailedPrecondition("driver at " + options_.address + " serves robot '" +
                                      described.robot_id() + "', not '" + options_.robot_id +
                                      "': refusing it (check the address in seekd.yaml)");
  }
  pb::StartSessionRequest request;
  request.set_lease_ms(static_cast<std::uint32_t>(options_.lease_s * 1000));
  request.set_client(options_.client_name);
  request.set_resume(last_session_);
  pb::SessionReply reply;
  SEEKD_RETURN_IF_ERROR(link_->Call(&pb::RobotDriver::Stub::StartSession, request, &reply,
                                    In(options_.connect_timeout_s), "StartSession",
                                    options_.address));
  clock_->Rebase(reply.robot_time_s());
  RemoteInfo info;
  info.driver = described.driver();
  info.footprint_radius_m = described.footprint_radius_m();
  info.time_scale = described.time_scale();
  for (int c : described.capabilities()) {
    info.place_at |= c == pb::PLACE_AT;
    info.detect |= c == pb::DETECT;
    info.capture |= c == pb::CAPTURE;
    info.tilt_camera |= c == pb::TILT_CAMERA;
  }
  info.camera = CameraModelOf(described.camera(), options_.robot_id);
  std::scoped_lock lock(mutex_);
  session_ = reply.session();
  last_session_ = session_;
  info_ = info;
  health_ = Status::Ok();
  ++sessions_;
  changed_.notify_all();
  SPDLOG_INFO("robot {}: driver at {} connected ({}), session {} with a {} ms lease",
              options_.robot_id, options_.address, info.driver, session_, reply.lease_ms());
  return Status::Ok();
}

Status RemoteRobot::Beat() {
  SEEKD_ASSIGN_OR_RETURN(auto session, Session());
  pb::HeartbeatRequest request;
  request.set_session(session);
  pb::HeartbeatReply reply;
  SEEKD_RETURN_IF_ERROR(link_->Call(&pb::RobotDriver::Stub::Heartbeat, request, &reply,
                                    In(options_.lease_s), "Heartbeat", options_.address));
  clock_->Observe(reply.robot_time_s());
  return Status::Ok();
}

Result<std::string> RemoteRobot::Session() const {
  std::scoped_lock lock(mutex_);
  if (session_.empty()) return health_.ok() ? Status::Unavailable("no session") : health_;
  return session_;
}

void RemoteRobot::Lost(const std::string& session, const Status& why) {
  std::scoped_lock lock(mutex_);
  if (session_ != session) return;  // already replaced
  SPDLOG_WARN("robot {}: lost the driver's session {}: {}", options_.robot_id, session,
              why.message());
  session_.clear();
  health_ = Status::Unavailable(why.message());
  changed_.notify_all();
}

Result<Pose2D> RemoteRobot::GetPose(Deadline deadline) {
  pb::PoseReply reply;
  SEEKD_RETURN_IF_ERROR(link_->Call(&pb::RobotDriver::Stub::GetPose, pb::GetPoseRequest(), &reply,
                                    deadline, "GetPose", options_.address));
  clock_->Observe(reply.robot_time_s());
  const auto& p = reply.pose();
  constexpr double kFar = 1e5;  // m: no home is 100 km across
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.yaw()) ||
      std::abs(p.x()) > kFar || std::abs(p.y()) > kFar) {
    return Status(StatusCode::kAborted, "driver at " + options_.address +
                                            " reports a pose that is not a place (" +
                                            std::to_string(p.x()) + ", " + std::to_string(p.y()) +
                                            ", " + std::to_string(p.yaw()) + "): treated as lost");
  }
  return Pose2D{p.x(), p.y(), p.yaw()};
}

// A motion's outcome: losing the driver mid-call ends the session, so that the keeper
// reconnects.
Status RemoteRobot::Settle(const std::string& session, Status outcome, double robot_time_s) {
  if (outcome.code() == StatusCode::kUnavailable) Lost(session, outcome);
  if (outcome.ok()) clock_->Observe(robot_time_s);
  return outcome;
}

Status RemoteRobot::NavigateTo(const Pose2D& goal, Deadline deadline, std::stop_token stop) {
  SEEKD_ASSIGN_OR_RETURN(auto session, Session());
  pb::NavigateToRequest request;
  request.set_session(session);
  *request.mutable_goal() = ToPb(goal);
  pb::MotionReply reply;
  const Status outcome = link_->Call(&pb::RobotDriver::Stub::NavigateTo, request, &reply, deadline,
                                     "NavigateTo", options_.address, stop);
  return Settle(session, outcome, reply.robot_time_s());
}

Status RemoteRobot::Rotate(double angle_rad, Deadline deadline) {
  SEEKD_ASSIGN_OR_RETURN(auto session, Session());
  pb::RotateRequest request;
  request.set_session(session);
  request.set_angle_rad(angle_rad);
  pb::MotionReply reply;
  const Status outcome = link_->Call(&pb::RobotDriver::Stub::Rotate, request, &reply, deadline,
                                     "Rotate", options_.address);
  return Settle(session, outcome, reply.robot_time_s());
}

Status RemoteRobot::DriveStraight(double distance_m, Deadline deadline) {
  SEEKD_ASSIGN_OR_RETURN(auto session, Session());
  pb::DriveStraightRequest request;
  request.set_session(session);
  request.set_distance_m(distance_m);
  pb::MotionReply reply;
  const Status outcome = link_->Call(&pb::RobotDriver::Stub::DriveStraight, request, &reply,
                                     deadline, "DriveStraight", options_.address);
  return Settle(session, outcome, reply.robot_time_s());
}

Status RemoteRobot::ApproachSurface(double distance_m, Deadline deadline) {
  SEEKD_ASSIGN_OR_RETURN(auto session, Session());
  pb::ApproachSurfaceRequest request;
  request.set_session(session);
  request.set_distance_m(distance_m);
  pb::MotionReply reply;
  const Status outcome = link_->Call(&pb::RobotDriver::Stub::ApproachSurface, request, &reply,
                                     deadline, "ApproachSurface", options_.address);
  return Settle(session, outcome, reply.robot_time_s());
}

Status RemoteRobot::TiltCamera(double pitch_rad, Deadline deadline) {
  if (auto i = info(); !i || !i->tilt_camera) {
    return Status(StatusCode::kUnimplemented, "this robot's camera does not tilt");
  }
  SEEKD_ASSIGN_OR_RETURN(auto session, Session());
  pb::TiltCameraRequest request;
  request.set_session(session);
  request.set_pitch_rad(pitch_rad);
  pb::MotionReply reply;
  const Status outcome = link_->Call(&pb::RobotDriver::Stub::TiltCamera, request, &reply, deadline,
                                     "TiltCamera", options_.address);
  return Settle(session, outcome, reply.robot_time_s());
}

Placeable* RemoteRobot::placeable() {
  const auto i = info();
  return i && !i->place_at ? nullptr : this;
}

Status RemoteRobot::PlaceAt(const Pose2D& pose, Deadline deadline) {
  if (auto i = info(); i && !i->place_at) {
    return Status(StatusCode::kUnimplemented, "this robot cannot be placed; it starts where it is");
  }
  SEEKD_ASSIGN_OR_RETURN(auto session, Session());
  pb::PlaceAtRequest request;
  request.set_session(session);
  *request.mutable_pose() = ToPb(pose);
  pb::MotionReply reply;
  const Status outcome = link_->Call(&pb::RobotDriver::Stub::PlaceAt, request, &reply, deadline,
                                     "PlaceAt", options_.address);
  return Settle(session, outcome, reply.robot_time_s());
}

Result<bool> RemoteRobot::ObstructionAhead(double range_m, Deadline deadline) {
  pb::ObstructionAheadRequest request;
  request.set_range_m(range_m);
  pb::ObstructionReply reply;
  SEEKD_RETURN_IF_ERROR(link_->Call(&pb::RobotDriver::Stub::ObstructionAhead, request, &reply,
                                    deadline, "ObstructionAhead", options_.address));
  clock_->Observe(reply.robot_time_s());
  return reply.obstructed();
}

Status RemoteRobot::Stop() {
  pb::MotionReply reply;
  return link_->Call(&pb::RobotDriver::Stub::Stop, pb::StopRequest(), &reply, In(1), "Stop",
                     options_.address);
}

Result<std::vector<Detection>> RemoteRobot::Detect(const std::vector<std::string>& targets,
                                                   double budget_s, Deadline deadline) {
  if (auto i = info(); i && !i->detect) {
    return Status::FailedPrecondition("robot " + options_.robot_id + "'s driver (" + i->driver +
                                      ") has no detector of its own (DETECT capability)");
  }
  SEEKD_ASSIGN_OR_RETURN(auto session, Session());
  pb::DetectRequest request;
  request.set_session(session);
  for (const auto& t : targets) request.add_targets(t);
  request.set_budget_s(budget_s);
  pb::DetectReply reply;
  const Status outcome = link_->Call(&pb::RobotDriver::Stub::Detect, request, &reply, deadline,
                                     "Detect", options_.address);
  SEEKD_RETURN_IF_ERROR(Settle(session, outcome, reply.robot_time_s()));
  std::vector<Detection> out;
  for (const auto& d : reply.detections()) {
    if (!std::isfinite(d.x()) || !std::isfinite(d.y()) || !std::isfinite(d.confidence())) {
      continue;  // a detection that is not a place or a number is dropped, not believed
    }
    out.push_back({d.object(), std::clamp(d.confidence(), 0.0, 1.0), {d.x(), d.y()}});
  }
  return out;
}

Result<CameraFrame> RemoteRobot::Capture(Deadline deadline) {
  if (auto i = info(); i && !i->capture) {
    return Status::FailedPrecondition("robot " + options_.robot_id + "'s driver (" + i->driver +
                                      ") has no camera (CAPTURE capability)");
  }
  pb::Frame reply;
  SEEKD_RETURN_IF_ERROR(link_->Call(&pb::RobotDriver::Stub::Capture, pb::CaptureRequest(), &reply,
                                    deadline, "Capture", options_.address));
  clock_->Observe(reply.robot_time_s());
  const auto& k = reply.intrinsics();
  const auto& p = reply.camera_pose();
  CameraFrame f;
  f.data = reply.data();
  f.media_type = reply.media_type();
  f.width = static_cast<int>(reply.width()), f.height = static_cast<int>(reply.height());
  f.fx = k.fx(), f.fy = k.fy(), f.cx = k.cx(), f.cy = k.cy();
  f.x = p.x(), f.y = p.y(), f.z = p.z(), f.qx = p.qx(), f.qy = p.qy(), f.qz = p.qz(), f.qw = p.qw();
  f.stamp_s = reply.robot_time_s();
  if (Status s = CheckFrame(f); !s.ok()) {
    return Status::Internal("robot " + options_.robot_id + "'s driver sent " + s.message());
  }
  return f;
}

}  // namespace seekd::hw
