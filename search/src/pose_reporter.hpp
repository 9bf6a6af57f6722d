#pragma once
// POSE events while the robot drives: one thread for the run, which every pose_update_s of wall
// time asks the robot where it is and tells it when it has moved 2 cm or more since the last
// pose told, so that a map can show it moving. It reads the run's counters only while the run's
// thread waits for the drive, which changes none of them.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <stop_token>
#include <thread>

#include "recorder.hpp"
#include "run_state.hpp"

namespace seekd::search {

class PoseReporter {
 public:
  PoseReporter(RunState& run, Recorder& recorder) : run_(run), recorder_(recorder) {}
  ~PoseReporter();  // stops the thread and joins it

  // Starts the reports of a drive to `location`, or (null) ends them, waiting for one being told.
  void Report(const storage::LocationRecord* location);

 private:
  void Run(std::stop_token stop);
  void TellPose(const storage::LocationRecord& location, Pose2D& told,
                std::chrono::milliseconds timeout);

  RunState& run_;
  Recorder& recorder_;
  std::mutex mutex_;
  std::condition_variable_any changed_;
  const storage::LocationRecord* location_ = nullptr;  // set while driving there
  std::uint64_t drive_ = 0;                            // counts the drives
  bool busy_ = false;                                  // telling a pose
  std::jthread thread_;  // last: stopped and joined before the rest goes
};

}  // namespace seekd::search
