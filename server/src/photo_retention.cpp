#include "seekd/server/photo_retention.hpp"

#include <spdlog/spdlog.h>

#include "seekd/storage/image_repository.hpp"

namespace seekd::server {

PhotoRetention::PhotoRetention(storage::Database& db, Clock::Ptr calendar, double days,
                               std::chrono::milliseconds every)
    : db_(db), calendar_(std::move(calendar)), days_(days), every_(every) {
  if (days_ <= 0) return;
  if (auto swept = Sweep(); !swept.ok()) {
    SPDLOG_WARN("photos: the sweep of photos older than {} days failed: {}", days_,
                swept.status().message());
  }
  thread_ = std::jthread([this](std::stop_token stop) { Run(stop); });
}

PhotoRetention::~PhotoRetention() {
  thread_.request_stop();
  wake_.notify_all();
}

Result<int> PhotoRetention::Sweep() {
  auto deleted = storage::ImageRepository(db_).DeletePhotosBefore(calendar_->NowS() - days_ * 86400);
  if (deleted.ok() && *deleted > 0) {
    SPDLOG_INFO("photos: {} detection photo(s) older than {} days deleted", *deleted, days_);
  }
  return deleted;
}

void PhotoRetention::Run(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait_for(lock, stop, every_, [] { return false; });  // returns on stop or timeout
    if (stop.stop_requested()) return;
    lock.unlock();
    if (auto swept = Sweep(); !swept.ok()) {
      SPDLOG_WARN("photos: the sweep failed: {}", swept.status().message());
    }
    lock.lock();
  }
}

}  // namespace seekd::server
