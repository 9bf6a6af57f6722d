#include "pose_reporter.hpp"

#include <cmath>

namespace seekd::search {

PoseReporter::~PoseReporter() = default;  // thread_ (the last member) is stopped and joined

void PoseReporter::Report(const storage::LocationRecord* location) {
  if (!thread_.joinable()) thread_ = std::jthread([this](std::stop_token stop) { Run(stop); });
  std::unique_lock lock(mutex_);
  location_ = location;
  if (location != nullptr) ++drive_;
  changed_.notify_all();
  if (location == nullptr) changed_.wait(lock, [&] { return !busy_; });
}

void PoseReporter::Run(std::stop_token stop) {
  const auto interval = std::chrono::milliseconds(std::lround(run_.robot.pose_update_s * 1000));
  std::unique_lock lock(mutex_);
  std::uint64_t drive = 0;
  Pose2D told;
  for (;;) {
    if (!changed_.wait(lock, stop, [&] { return location_ != nullptr; })) return;
    if (drive_ != drive) {
      drive = drive_;
      told = run_.pose;
    }
    const bool ended = changed_.wait_for(lock, stop, interval,
                                         [&] { return location_ == nullptr || drive_ != drive; });
    if (stop.stop_requested()) return;
    if (ended) continue;
    busy_ = true;
    const storage::LocationRecord& location = *location_;
    lock.unlock();
    TellPose(location, told, interval);
    lock.lock();
    busy_ = false;
    changed_.notify_all();
  }
}

void PoseReporter::TellPose(const storage::LocationRecord& location, Pose2D& told,
                            std::chrono::milliseconds timeout) {
  const auto pose = run_.robot.robot->GetPose(std::chrono::steady_clock::now() + timeout);
  if (!pose.ok() || (pose->xy() - told.xy()).norm() < 0.02) return;
  told = *pose;
  SearchEvent e = recorder_.At(EventKind::kPose, location);
  e.robot_pose = told;
  recorder_.Tell(std::move(e));
}

}  // namespace seekd::search
