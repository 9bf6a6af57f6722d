#include "seekd/server/instance_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace seekd::server {
namespace {

std::string ReadHolder(int fd) {
  char buffer[32] = {};
  const ssize_t n = pread(fd, buffer, sizeof buffer - 1, 0);
  std::string pid(buffer, n > 0 ? static_cast<size_t>(n) : 0);
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid;
}

}  // namespace

Result<std::unique_ptr<InstanceLock>> InstanceLock::Acquire(const std::filesystem::path& db_path) {
  if (db_path.empty() || db_path == ":memory:") {
    return std::unique_ptr<InstanceLock>(new InstanceLock(-1));
  }
  std::error_code ec;
  if (db_path.has_parent_path()) std::filesystem::create_directories(db_path.parent_path(), ec);
  const std::string lock_path = db_path.string() + ".lock";
  const int fd = open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0640);
  if (fd < 0) {
    return Status::Unavailable(
        "cannot create the lock file '" + lock_path + "': " + std::strerror(errno) +
        (errno == EROFS || errno == EACCES ? " (the database folder must be writable by seekd)"
                                           : ""));
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const std::string holder = ReadHolder(fd);
    close(fd);
    return Status::FailedPrecondition("the database '" + db_path.string() +
                                      "' is in use by another seekd" +
                                      (holder.empty() ? "" : " (pid " + holder + ")") +
                                      "; stop that server first, or give this one another --db");
  }
  const std::string pid = std::to_string(getpid()) + "\n";
  if (ftruncate(fd, 0) != 0 || pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The lock holds all the same; only the message for a second server loses the pid.
  }
  return std::unique_ptr<InstanceLock>(new InstanceLock(fd));
}

InstanceLock::~InstanceLock() {
  if (fd_ >= 0) close(fd_);  // closing the last descriptor releases the flock
}

}  // namespace seekd::server
