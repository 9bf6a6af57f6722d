#pragma once
// One database, one server: an exclusive lock on `<database>.lock`, held for the server's life.

#include <filesystem>
#include <memory>

#include "seekd/core/status.hpp"

namespace seekd::server {

// An flock(2) on a lock file beside the database. The kernel releases it when the process ends
// in any way (kill -9 included), so a crash never leaves a stale lock; the file keeps the
// holder's pid only to name it in the message.
class InstanceLock {
 public:
  // Takes the lock for `db_path`. FAILED_PRECONDITION naming the other process's pid when a
  // live server holds it; UNAVAILABLE when the lock file cannot be created (e.g. a read-only
  // folder). An in-memory database (":memory:") needs no lock: returns an empty lock.
  [[nodiscard]] static Result<std::unique_ptr<InstanceLock>> Acquire(
      const std::filesystem::path& db_path);
  ~InstanceLock();
  InstanceLock(const InstanceLock&) = delete;
  InstanceLock& operator=(const InstanceLock&) = delete;

 private:
  explicit InstanceLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace seekd::server
