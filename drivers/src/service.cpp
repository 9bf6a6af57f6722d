#include "seekd/driver/service.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <random>

namespace seekd::driver {
namespace {

using std::chrono::steady_clock;

// A call without a deadline still ends: an hour is longer than any motion of a home robot.
hw::Deadline DeadlineOf(const grpc::ServerContext* context) {
  const auto deadline = context->deadline();
  const auto cap = std::chrono::system_clock::now() + std::chrono::hours(1);
  const auto wall = std::min(deadline, cap);
  return steady_clock::now() + std::chrono::duration_cast<steady_clock::duration>(
                                   wall - std::chrono::system_clock::now());
}

void SetPose(const Pose2D& p, pb::Pose2D* out) {
  out->set_x(p.x);
  out->set_y(p.y);
  out->set_yaw(p.yaw);
}

Pose2D PoseOf(const pb::Pose2D& p) { return {p.x(), p.y(), p.yaw()}; }

bool Finite(const pb::Pose2D& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.yaw());
}

std::string NewSessionId() {
  std::random_device rd;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%08x%08x%08x", rd(), rd(), rd());
  return buf;
}

}  // namespace

grpc::Status ToGrpc(const Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return {static_cast<grpc::StatusCode>(static_cast<int>(status.code())), status.message()};
}

DriverService::DriverService(DriverIdentity identity, hw::RobotAdapter::Ptr robot,
                             hw::Detector::Ptr detector, Clock::Ptr clock, hw::Camera::Ptr camera)
    : identity_(std::move(identity)),
      robot_(std::move(robot)),
      detector_(std::move(detector)),
      clock_(std::move(clock)),
      camera_(std::move(camera)),
      watchdog_([this](std::stop_token stop) { Watch(stop); }) {}

DriverService::~DriverService() {
  watchdog_.request_stop();
  if (watchdog_.joinable()) watchdog_.join();
}

std::string DriverService::session() const {
  std::scoped_lock lock(mutex_);
  return session_;
}

bool DriverService::Has(pb::Capability capability) const {
  for (auto c : identity_.capabilities) {
    if (c == capability) return true;
  }
  return false;
}

// Every 20 ms: a lapsed session stops the robot (within lease + 20 ms), and so does a motion
// whose call seekd cancelled or let pass its deadline (the synchronous API has no cancel
// callback).
void DriverService::Watch(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  while (!tick_.wait_for(lock, stop, std::chrono::milliseconds(20), [] { return false; })) {
    if (stop.stop_requested()) return;
    if (!session_.empty() && steady_clock::now() - last_heartbeat_ > lease_) {
      EndSession("no heartbeat for " + std::to_string(lease_.count()) + " ms");
    }
    for (auto& [motion, context] : motions_) {
      if (context->IsCancelled() && !motion->stop_requested()) {
        motion->request_stop();
        (void)robot_->Stop();
      }
    }
  }
}

void DriverService::EndSession(const std::string& why) {
  SPDLOG_WARN("driver {}: session {} ended ({}); stopping the robot", identity_.robot_id, session_,
              why);
  session_.clear();
  for (auto& m : motions_) m.first->request_stop();
  if (Status s = robot_->Stop(); !s.ok()) {
    SPDLOG_ERROR("driver {}: the robot did not take the stop: {}", identity_.robot_id, s.message());
  }
}

Status DriverService::CheckSession(const std::string& session) {
  std::scoped_lock lock(mutex_);
  if (session_.empty()) {
    return Status::Unavailable("no live session: start one (StartSession) and keep it alive");
  }
  if (session != session_) {
    return Status::Unavailable("session " + session + " is not the live one (it lapsed or " +
                               "another client started a session)");
  }
  return Status::Ok();
}

grpc::Status DriverService::Describe(grpc::ServerContext*, const pb::DescribeRequest*,
                                     pb::DriverInfo* reply) {
  ++calls_;
  reply->set_robot_id(identity_.robot_id);
  reply->set_driver(identity_.driver);
  for (auto c : identity_.capabilities) reply->add_capabilities(c);
  reply->set_footprint_radius_m(identity_.footprint_radius_m);
  *reply->mutable_camera() = identity_.camera;
  reply->set_time_scale(identity_.time_scale);
  reply->set_robot_time_s(clock_->NowS());
  return grpc::Status::OK;
}

grpc::Status DriverService::StartSession(grpc::ServerContext*,
                                         const pb::StartSessionRequest* request,
                                         pb::SessionReply* reply) {
  ++calls_;
  if (request->lease_ms() < 50) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "lease_ms must be at least 50"};
  }
  std::scoped_lock lock(mutex_);
  if (!session_.empty() && request->resume() == session_) {
    last_heartbeat_ = steady_clock::now();
    SPDLOG_INFO("driver {}: session {} resumed by {}", identity_.robot_id, session_,
                request->client());
  } else if (!session_.empty()) {
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "robot " + identity_.robot_id + " is driven by another session (" + session_client_ +
                "); it lapses " + std::to_string(lease_.count()) + " ms after its last heartbeat"};
  } else {
    session_ = NewSessionId();
    session_client_ = request->client().empty() ? "a client" : request->client();
    lease_ = std::min(std::chrono::milliseconds(request->lease_ms()), kMaxLease);
    last_heartbeat_ = steady_clock::now();
    SPDLOG_INFO("driver {}: session {} started by {} (lease {} ms)", identity_.robot_id, session_,
                session_client_, lease_.count());
  }
  reply->set_session(session_);
  reply->set_lease_ms(static_cast<std::uint32_t>(lease_.count()));
  reply->set_robot_time_s(clock_->NowS());
  return grpc::Status::OK;
}

grpc::Status DriverService::Heartbeat(grpc::ServerContext*, const pb::HeartbeatRequest* request,
                                      pb::HeartbeatReply* reply) {
  ++calls_;
  if (Status s = CheckSession(request->session()); !s.ok()) return ToGrpc(s);
  {
    std::scoped_lock lock(mutex_);
    last_heartbeat_ = steady_clock::now();
  }
  reply->set_robot_time_s(clock_->NowS());
  return grpc::Status::OK;
}

grpc::Status DriverService::GetPose(grpc::ServerContext* context, const pb::GetPoseRequest*,
                                    pb::PoseReply* reply) {
  ++calls_;
  auto pose = robot_->GetPose(DeadlineOf(context));
  if (!pose.ok()) return ToGrpc(pose.status());
  SetPose(*pose, reply->mutable_pose());
  reply->set_robot_time_s(clock_->NowS());
  return grpc::Status::OK;
}

grpc::Status DriverService::RunMotion(grpc::ServerContext* context, const std::string& session,
                                      const char* what, const Motion& motion,
                                      pb::MotionReply* reply) {
  if (Status s = CheckSession(session); !s.ok()) return ToGrpc(s);
  std::stop_source stop;
  {
    std::scoped_lock lock(mutex_);
    motions_[&stop] = context;
  }
  const Status outcome = motion(DeadlineOf(context), stop.get_token());
  {
    std::scoped_lock lock(mutex_);
    motions_.erase(&stop);
  }
  Status result = outcome;
  if (result.ok() && stop.stop_requested()) {
    result = Status(StatusCode::kCancelled, std::string(what) + " was stopped");
  }
  if (!result.ok()) {
    SPDLOG_INFO("driver {}: {} failed: {}", identity_.robot_id, what, result.message());
    return ToGrpc(result);
  }
  if (auto pose = robot_->GetPose(DeadlineOf(context)); pose.ok()) {
    SetPose(*pose, reply->mutable_pose());
  }
  reply->set_robot_time_s(clock_->NowS());
  return grpc::Status::OK;
}

grpc::Status DriverService::NavigateTo(grpc::ServerContext* context,
                                       const pb::NavigateToRequest* request,
                                       pb::MotionReply* reply) {
  ++calls_;
  if (!Finite(request->goal())) return {grpc::StatusCode::INVALID_ARGUMENT, "goal is not finite"};
  const Pose2D goal = PoseOf(request->goal());
  return RunMotion(
      context, request->session(), "NavigateTo",
      [&](hw::Deadline d, std::stop_token stop) { return robot_->NavigateTo(goal, d, stop); },
      reply);
}

grpc::Status DriverService::Rotate(grpc::ServerContext* context, const pb::RotateRequest* request,
                                   pb::MotionReply* reply) {
  ++calls_;
  if (!std::isfinite(request->angle_rad())) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "angle_rad is not finite"};
  }
  return RunMotion(
      context, request->session(), "Rotate",
      [&](hw::Deadline d, std::stop_token) { return robot_->Rotate(request->angle_rad(), d); },
      reply);
}

grpc::Status DriverService::DriveStraight(grpc::ServerContext* context,
                                          const pb::DriveStraightRequest* request,
                                          pb::MotionReply* reply) {
  ++calls_;
  if (!std::isfinite(request->distance_m())) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "distance_m is not finite"};
  }
  return RunMotion(
      context, request->session(), "DriveStraight",
      [&](hw::Deadline d, std::stop_token) {
        return robot_->DriveStraight(request->distance_m(), d);
      },
      reply);
}

grpc::Status DriverService::ApproachSurface(grpc::ServerContext* context,
                                            const pb::ApproachSurfaceRequest* request,
                                            pb::MotionReply* reply) {
  ++calls_;
  if (!std::isfinite(request->distance_m()) || request->distance_m() < 0) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "distance_m must be a finite, positive number"};
  }
  return RunMotion(
      context, request->session(), "ApproachSurface",
      [&](hw::Deadline d, std::stop_token) {
        return robot_->ApproachSurface(request->distance_m(), d);
      },
      reply);
}

grpc::Status DriverService::PlaceAt(grpc::ServerContext* context, const pb::PlaceAtRequest* request,
                                    pb::MotionReply* reply) {
  ++calls_;
  hw::Placeable* placeable = robot_->placeable();
  if (!Has(pb::PLACE_AT) || placeable == nullptr) {
    return {grpc::StatusCode::UNIMPLEMENTED, "this robot cannot be placed; it starts where it is"};
  }
  if (!Finite(request->pose())) return {grpc::StatusCode::INVALID_ARGUMENT, "pose is not finite"};
  const Pose2D pose = PoseOf(request->pose());
  return RunMotion(
      context, request->session(), "PlaceAt",
      [&](hw::Deadline d, std::stop_token) { return placeable->PlaceAt(pose, d); }, reply);
}

grpc::Status DriverService::TiltCamera(grpc::ServerContext* context,
                                       const pb::TiltCameraRequest* request,
                                       pb::MotionReply* reply) {
  ++calls_;
  if (!Has(pb::TILT_CAMERA))
    return {grpc::StatusCode::UNIMPLEMENTED, "this robot's camera does not tilt"};
  if (!std::isfinite(request->pitch_rad())) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "pitch_rad is not finite"};
  }
  return RunMotion(
      context, request->session(), "TiltCamera",
      [&](hw::Deadline d, std::stop_token) { return robot_->TiltCamera(request->pitch_rad(), d); },
      reply);
}

grpc::Status DriverService::ObstructionAhead(grpc::ServerContext* context,
                                             const pb::ObstructionAheadRequest* request,
                                             pb::ObstructionReply* reply) {
  ++calls_;
  if (!std::isfinite(request->range_m()) || request->range_m() <= 0) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "range_m must be a finite, positive number"};
  }
  auto obstructed = robot_->ObstructionAhead(request->range_m(), DeadlineOf(context));
  if (!obstructed.ok()) return ToGrpc(obstructed.status());
  reply->set_obstructed(*obstructed);
  reply->set_robot_time_s(clock_->NowS());
  return grpc::Status::OK;
}

grpc::Status DriverService::Stop(grpc::ServerContext*, const pb::StopRequest*,
                                 pb::MotionReply* reply) {
  ++calls_;
  {
    std::scoped_lock lock(mutex_);
    for (auto& m : motions_) m.first->request_stop();
  }
  if (Status s = robot_->Stop(); !s.ok()) return ToGrpc(s);
  reply->set_robot_time_s(clock_->NowS());
  return grpc::Status::OK;
}

grpc::Status DriverService::Detect(grpc::ServerContext* context, const pb::DetectRequest* request,
                                   pb::DetectReply* reply) {
  ++calls_;
  if (!detector_ || !Has(pb::DETECT)) {
    return {grpc::StatusCode::UNIMPLEMENTED, "this driver has no detector of its own"};
  }
  if (!std::isfinite(request->budget_s()) || request->budget_s() < 0) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "budget_s must be a finite, positive number"};
  }
  if (Status s = CheckSession(request->session()); !s.ok()) return ToGrpc(s);
  const std::vector<std::string> targets(request->targets().begin(), request->targets().end());
  auto seen = detector_->Detect(targets, request->budget_s(), DeadlineOf(context));
  if (!seen.ok()) return ToGrpc(seen.status());
  for (const auto& d : *seen) {
    auto* out = reply->add_detections();
    out->set_object(d.object);
    out->set_confidence(d.confidence);
    out->set_x(d.position.x());
    out->set_y(d.position.y());
  }
  reply->set_robot_time_s(clock_->NowS());
  return grpc::Status::OK;
}

grpc::Status DriverService::Capture(grpc::ServerContext* context, const pb::CaptureRequest*,
                                    pb::Frame* reply) {
  ++calls_;
  if (!camera_ || !Has(pb::CAPTURE)) {
    return {grpc::StatusCode::UNIMPLEMENTED, "this driver has no camera"};
  }
  auto frame = camera_->Capture(DeadlineOf(context));
  if (!frame.ok()) return ToGrpc(frame.status());
  reply->set_data(frame->data);
  reply->set_media_type(frame->media_type);
  reply->set_width(static_cast<std::uint32_t>(frame->width));
  reply->set_height(static_cast<std::uint32_t>(frame->height));
  auto* k = reply->mutable_intrinsics();
  k->set_fx(frame->fx);
  k->set_fy(frame->fy);
  k->set_cx(frame->cx);
  k->set_cy(frame->cy);
  auto* p = reply->mutable_camera_pose();
  p->set_x(frame->x);
  p->set_y(frame->y);
  p->set_z(frame->z);
  p->set_qx(frame->qx);
  p->set_qy(frame->qy);
  p->set_qz(frame->qz);
  p->set_qw(frame->qw);
  reply->set_robot_time_s(frame->stamp_s);
  return grpc::Status::OK;
}

}  // namespace seekd::driver
