#pragma once
// Detection photos are kept for a set number of days, then deleted: they may show people, and
// the home's database is the only place they are. The sweep runs when the server starts and
// then every hour; the events that named a deleted photo stay, and GetDetectionImage says the
// photo is no longer kept.

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "seekd/core/clock.hpp"
#include "seekd/core/status.hpp"
#include "seekd/storage/database.hpp"

namespace seekd::server {

class PhotoRetention {
 public:
  // `days`: how long a photo is kept; 0 keeps every photo (no sweep). `calendar`: Unix seconds.
  PhotoRetention(storage::Database& db, Clock::Ptr calendar, double days,
                 std::chrono::milliseconds every = std::chrono::hours(1));
  ~PhotoRetention();

  // Deletes the photos older than the retention now; how many.
  Result<int> Sweep();

 private:
  void Run(std::stop_token stop);

  storage::Database& db_;
  Clock::Ptr calendar_;
  double days_;
  std::chrono::milliseconds every_;
  std::mutex mutex_;
  std::condition_variable_any wake_;
  std::jthread thread_;  // last: stopped and joined before the rest goes
};

}  // namespace seekd::server
