#include "seekd/hw/guarded.hpp"

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

namespace seekd::hw {
namespace {

// Worker threads for adapter calls, kept between calls (a thread per call cost more than most
// calls). A call takes an idle worker or starts one; a worker idle for kIdle ends. A call
// abandoned at its deadline keeps its worker until the adapter returns.
class Workers {
 public:
  static Workers& Instance() {
    static Workers* workers = new Workers;  // never destroyed: detached workers use it
    return *workers;
  }

  void Run(std::function<void()> task) {
    std::unique_lock lock(mutex_);
    tasks_.push_back(std::move(task));
    if (idle_ >= tasks_.size()) {
      wake_.notify_one();
      return;
    }
    lock.unlock();
    std::thread([this] { Work(); }).detach();
  }

 private:
  static constexpr auto kIdle = std::chrono::seconds(30);

  void Work() {
    std::unique_lock lock(mutex_);
    for (;;) {
      ++idle_;
      const bool got = wake_.wait_for(lock, kIdle, [&] { return !tasks_.empty(); });
      --idle_;
      if (!got) return;
      std::function<void()> task = std::move(tasks_.front());
      tasks_.pop_front();
      lock.unlock();
      task();
      lock.lock();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  std::size_t idle_ = 0;
};

// Makes `call`, turning an exception into INTERNAL.
template <typename R, typename F>
R Caught(const char* what, F& call) {
  try {
    return call();
  } catch (const std::exception& e) {
    return Status::Internal(std::string("adapter threw in ") + what + ": " + e.what());
  } catch (...) {
    return Status::Internal(std::string("adapter threw in ") + what);
  }
}

// Runs `call` on a worker; waits for it until `deadline`. The shared state outlives an
// abandoned call, which may finish (and be ignored) later. With kOnCallersThread, runs it here.
template <typename R, typename F>
R RunGuarded(GuardCalls calls, Deadline deadline, const char* what, F call) {
  if (calls == GuardCalls::kOnCallersThread) return Caught<R>(what, call);
  struct Shared {
    std::mutex mutex;
    std::condition_variable done;
    std::optional<R> result;
  };
  auto shared = std::make_shared<Shared>();
  Workers::Instance().Run([shared, call = std::move(call), what]() mutable {
    std::optional<R> r(Caught<R>(what, call));
    std::scoped_lock lock(shared->mutex);
    shared->result = std::move(r);
    shared->done.notify_all();
  });
  std::unique_lock lock(shared->mutex);
  if (!shared->done.wait_until(lock, deadline, [&] { return shared->result.has_value(); })) {
    return Status(StatusCode::kDeadlineExceeded,
                  std::string("adapter did not answer ") + what + " before its deadline");
  }
  return std::move(*shared->result);
}

}  // namespace

Result<Pose2D> GuardedRobot::GetPose(Deadline deadline) {
  return RunGuarded<Result<Pose2D>>(
      calls_, deadline, "GetPose", [inner = inner_, deadline] { return inner->GetPose(deadline); });
}

Status GuardedRobot::NavigateTo(const Pose2D& goal, Deadline deadline, std::stop_token stop) {
  return RunGuarded<Status>(calls_, deadline, "NavigateTo", [inner = inner_, goal, deadline, stop] {
    return inner->NavigateTo(goal, deadline, stop);
  });
}

Status GuardedRobot::PlaceAt(const Pose2D& pose, Deadline deadline) {
  return RunGuarded<Status>(calls_, deadline, "PlaceAt", [inner = inner_, pose, deadline] {
    return inner->placeable()->PlaceAt(pose, deadline);
  });
}

Status GuardedRobot::Rotate(double angle_rad, Deadline deadline) {
  return RunGuarded<Status>(calls_, deadline, "Rotate", [inner = inner_, angle_rad, deadline] {
    return inner->Rotate(angle_rad, deadline);
  });
}

Status GuardedRobot::DriveStraight(double distance_m, Deadline deadline) {
  return RunGuarded<Status>(calls_, deadline, "DriveStraight",
                            [inner = inner_, distance_m, deadline] {
                              return inner->DriveStraight(distance_m, deadline);
                            });
}

Status GuardedRobot::ApproachSurface(double distance_m, Deadline deadline) {
  return RunGuarded<Status>(calls_, deadline, "ApproachSurface",
                            [inner = inner_, distance_m, deadline] {
                              return inner->ApproachSurface(distance_m, deadline);
                            });
}

Result<bool> GuardedRobot::ObstructionAhead(double range_m, Deadline deadline) {
  return RunGuarded<Result<bool>>(
      calls_, deadline, "ObstructionAhead",
      [inner = inner_, range_m, deadline] { return inner->ObstructionAhead(range_m, deadline); });
}

Status GuardedRobot::TiltCamera(double pitch_rad, Deadline deadline) {
  return RunGuarded<Status>(calls_, deadline, "TiltCamera", [inner = inner_, pitch_rad, deadline] {
    return inner->TiltCamera(pitch_rad, deadline);
  });
}

Status GuardedRobot::Stop() {
  return RunGuarded<Status>(calls_, std::chrono::steady_clock::now() + std::chrono::seconds(2),
                            "Stop", [inner = inner_] { return inner->Stop(); });
}

Result<std::vector<Detection>> GuardedDetector::Detect(const std::vector<std::string>& targets,
                                                       double budget_s, Deadline deadline) {
  return RunGuarded<Result<std::vector<Detection>>>(
      calls_, deadline, "Detect", [inner = inner_, targets, budget_s, deadline] {
        return inner->Detect(targets, budget_s, deadline);
      });
}

}  // namespace seekd::hw
