// One database, one server: a second seekd on the same file is refused.
#include "seekd/server/instance_lock.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include "seekd/server/server.hpp"
#include "test_support.hpp"

namespace seekd::server {
namespace {

using seekd::testing::TempDir;

ServerOptions OptionsFor(const std::filesystem::path& db) {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.db_path = db;
  return options;
}

TEST(InstanceLockTest, ASecondServerOnTheSameDatabaseIsRefusedAndNamesTheFirst) {
  TempDir dir;
  auto first = Server::Start(OptionsFor(dir.path() / "seekd.db"));
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  auto second = Server::Start(OptionsFor(dir.path() / "seekd.db"));
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(second.status().message().find("in use by another seekd (pid " +
                                           std::to_string(getpid()) + ")"),
            std::string::npos)
      << second.status().message();
  // Another database is no conflict.
  auto other = Server::Start(OptionsFor(dir.path() / "other.db"));
  EXPECT_TRUE(other.ok()) << other.status().ToString();
}

TEST(InstanceLockTest, TheLockIsFreeAgainOnceTheServerIsGone) {
  TempDir dir;
  {
    auto first = Server::Start(OptionsFor(dir.path() / "seekd.db"));
    ASSERT_TRUE(first.ok()) << first.status().ToString();
  }
  auto again = Server::Start(OptionsFor(dir.path() / "seekd.db"));
  EXPECT_TRUE(again.ok()) << again.status().ToString();
}

TEST(InstanceLockTest, AnInMemoryDatabaseNeedsNoLock) {
  auto a = InstanceLock::Acquire(":memory:");
  auto b = InstanceLock::Acquire(":memory:");
  EXPECT_TRUE(a.ok() && b.ok());
}

}  // namespace
}  // namespace seekd::server
