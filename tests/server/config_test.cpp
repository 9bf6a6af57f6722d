#include "seekd/server/config.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_support.hpp"

namespace seekd::server {
namespace {

using seekd::testing::TempDir;

Result<FileConfig> Load(const TempDir& dir, const std::string& text) {
  const auto path = dir.path() / "seekd.yaml";
  std::ofstream(path) << text;
  return LoadConfig(path);
}

TEST(ConfigTest, ReadsTheShippedDefault) {
  auto config = LoadConfig(std::filesystem::path(SEEKD_SOURCE_DIR) / "config/seekd.yaml");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_EQ(config->listen, "127.0.0.1:50051");
  ASSERT_EQ(config->robots.size(), 1u);
  const RobotConfig& sim = config->robots[0];
  EXPECT_EQ(sim.id, "sim-1");
  EXPECT_EQ(sim.adapter, "sim");
  EXPECT_DOUBLE_EQ(sim.sim.time_scale, 20);
  ASSERT_TRUE(sim.start.has_value());
  EXPECT_DOUBLE_EQ(sim.start->x, 8.5);
  EXPECT_EQ(sim.objects.size(), 6u);
}

TEST(ConfigTest, RefusesWhatItCannotBuild) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"robots:\n  - {id: r1, adapter: ros}\n", "unknown adapter type 'ros'"},
      {"robots:\n  - {id: r1, adapter: sim, wheels: 3}\n", "unknown key 'wheels'"},
      {"robots:\n  - {id: r1, adapter: sim}\n  - {id: r1, adapter: sim}\n", "declared twice"},
      {"robots:\n  - {id: r1, adapter: sim, detect_probability: 1.5}\n", "detect_probability"},
      {"robots:\n  - {adapter: sim}\n", "needs an id"},
      {"colour: blue\n", "unknown key 'colour'"},
      {"listen: [1, 2\n", "does not parse"},
  };
  for (const auto& [text, part] : cases) {
    auto config = Load(dir, text);
    ASSERT_FALSE(config.ok()) << text;
    EXPECT_EQ(config.status().code(), StatusCode::kInvalidArgument) << text;
    EXPECT_NE(config.status().message().find(part), std::string::npos) << config.status().message();
  }
  EXPECT_EQ(LoadConfig(dir.path() / "missing.yaml").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace seekd::server
