#include "seekd/server/config.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

TEST(ConfigTest, ReadsTheLogFormat) {
  TempDir dir;
  auto config = Load(dir, "log_format: json\nlog_level: warn\n");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_EQ(config->log_format, "json");
  EXPECT_EQ(config->log_level, "warn");
  EXPECT_FALSE(Load(dir, "log_level: info\n")->log_format.has_value());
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
      {"robots:\n  - {id: r1, adapter: remote}\n", "adapter remote needs an address"},
      {"robots:\n  - {id: r1, adapter: remote, address: 'h:1', noise: true}\n",
       "unknown key 'noise' for adapter remote"},
      {"robots:\n  - {id: r1, adapter: remote, address: 'h:1', lease_s: 2}\n", "lease_s"},
      {"robots:\n  - {id: r1, adapter: remote, address: 'h:1', tls_ca: /nonexistent.pem}\n",
       "cannot read '/nonexistent.pem'"},
      {"listen: [1, 2\n", "does not parse"},
      {"robots:\n  - {id: r1, adapter: sim, detector: yolo}\n", "detector must be sim or opencv"},
      {"robots:\n  - {id: r1, adapter: remote, address: 'h:1', detector: sim}\n",
       "detector must be driver, opencv, category or combined"},
      {"robots:\n  - {id: r1, adapter: sim, detector: category}\n",
       "detector category needs a camera that sees real objects: adapter remote"},
      {"models_dir: [a]\n", "'models_dir' must be a string"},
      {"photo_retention_days: -1\n", "'photo_retention_days' must be a number of days from 0"},
      {"photo_retention_days: forever\n", "'photo_retention_days' must be a number"},
      {"photo_role: nobody\n", "'photo_role' must be viewer, operator or admin"},
      {"robots:\n  - {id: r1, adapter: sim, detection_curve: /nonexistent.json}\n",
       "detection curve '/nonexistent.json' cannot be read"},
      {"robots:\n  - {id: r1, adapter: sim, camera: {zoom: 2}}\n", "unknown key 'zoom'"},
      {"robots:\n  - {id: r1, adapter: sim, pose_updates_hz: 50}\n", "pose_updates_hz"},
      {"robots:\n  - {id: r1, adapter: sim, camera: {height_m: 9}}\n", "camera.height_m"},
      {"robots:\n  - {id: r1, adapter: remote, address: 'h:1', camera: {height_m: 1}}\n",
       "unknown key 'camera' for adapter remote"},
      {"robots:\n  - {id: r1, adapter: sim, camera_pitch_deg: [40, 10]}\n", "min <= max"},
      {"robots:\n  - {id: r1, adapter: sim, camera_pitch_deg: [0, 95]}\n", "camera_pitch_deg[1]"},
      {"robots:\n  - {id: r1, adapter: sim, camera_pitch_deg: {a: 1}}\n", "[min, max]"},
      {"robots:\n  - {id: r1, adapter: sim, camera_height_m: 4}\n", "camera_height_m"},
      {"robots:\n  - {id: r1, adapter: sim, objects: [{object: k, xy: [1, 1], height_m: 3.5}]}\n",
       "objects.height_m"},
      {"robots:\n  - {id: r1, adapter: sim, speed_mps: 0.5}\n",
       "speed_mps: a simulated robot moves at its simulator's max_linear_mps"},
      {"robots:\n  - {id: r1, adapter: remote, address: 'h:1', speed_mps: 0}\n", "speed_mps"},
      {"robots:\n  - {id: r1, adapter: remote, address: 'h:1', angular_rps: 20}\n", "angular_rps"},
      {"robots:\n  - {id: r1, adapter: sim, detection_probability: 0.04}\n",
       "detection_probability and false_alarm_rate"},
      {"robots:\n  - {id: r1, adapter: sim, false_alarm_rate: 1.5}\n", "false_alarm_rate"},
  };
  for (const auto& [text, part] : cases) {
    auto config = Load(dir, text);
    ASSERT_FALSE(config.ok()) << text;
    EXPECT_EQ(config.status().code(), StatusCode::kInvalidArgument) << text;
    EXPECT_NE(config.status().message().find(part), std::string::npos) << config.status().message();
  }
  EXPECT_EQ(LoadConfig(dir.path() / "missing.yaml").status().code(), StatusCode::kNotFound);
}

TEST(ConfigTest, ReadsARobotBehindADriver) {
  TempDir dir;
  std::ofstream(dir.path() / "ca.pem") << "-----BEGIN CERTIFICATE-----\n";
  auto config = Load(dir,
                     "robots:\n"
                     "  - id: kitchen-bot\n"
                     "    adapter: remote\n"
                     "    address: robot.local:50061\n"
                     "    tls_ca: " +
                         (dir.path() / "ca.pem").string() +
                         "\n"
                         "    tls_server_name: kitchen-bot\n"
                         "    lease_s: 0.4\n"
                         "    reconnect_wait_s: 30\n"
                         "    call_timeout_s: 60\n"
                         "    pose_updates_hz: 5\n"
                         "    speed_mps: 0.7\n"
                         "    angular_rps: 1.5\n"
                         "    detection_probability: 0.75\n");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  const RobotConfig& r = config->robots.at(0);
  EXPECT_EQ(r.adapter, "remote");
  EXPECT_EQ(r.remote.robot_id, "kitchen-bot");
  EXPECT_EQ(r.remote.address, "robot.local:50061");
  EXPECT_EQ(r.remote.tls_ca_pem, "-----BEGIN CERTIFICATE-----\n");
  EXPECT_EQ(r.remote.tls_server_name, "kitchen-bot");
  EXPECT_DOUBLE_EQ(r.remote.lease_s, 0.4);
  EXPECT_DOUBLE_EQ(r.remote.reconnect_wait_s, 30);
  EXPECT_DOUBLE_EQ(r.call_timeout_s, 60);
  EXPECT_DOUBLE_EQ(r.pose_updates_hz, 5);
  // Its own pace, for its plans; the false alarms it does not give are the default's.
  EXPECT_EQ(r.pace.speed_mps, 0.7);
  EXPECT_EQ(r.pace.angular_rps, 1.5);
  ASSERT_TRUE(r.pace.detector.has_value());
  EXPECT_DOUBLE_EQ(r.pace.detector->detection, 0.75);
  EXPECT_DOUBLE_EQ(r.pace.detector->false_alarm, planner::DetectorModel{}.false_alarm);
}

TEST(ConfigTest, ReadsAMeasuredDetectionCurveForTheSimulator) {
  TempDir dir;
  const std::string curve = std::string(SEEKD_DATA_DIR) + "/category-detector.json";
  auto config = Load(dir, "robots:\n  - {id: a, adapter: sim, object_width_m: 0.1, "
                          "detection_curve: '" + curve + "'}\n");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  const hw::SimOptions& o = config->robots[0].sim;
  ASSERT_GE(o.detection_curve.size(), 4u);
  for (size_t i = 1; i < o.detection_curve.size(); ++i) {
    EXPECT_GT(o.detection_curve[i].width_share, o.detection_curve[i - 1].width_share);
  }
  EXPECT_GT(o.false_alarm_rate, 0.0);
  EXPECT_LT(o.false_alarm_rate, 0.1);
  EXPECT_DOUBLE_EQ(o.object_width_m, 0.1);
  auto both = Load(dir, "robots:\n  - {id: a, adapter: sim, false_alarm_rate: 0.1, "
                        "detection_curve: '" + curve + "'}\n");
  EXPECT_NE(both.status().message().find("detection_curve sets the false alarm rate too"),
            std::string::npos)
      << both.status().message();
  std::ofstream(dir.path() / "bad.json") << R"({"curve": [{"width_share": 0.2, "probability": 2}],
      "false_alarm_rate": 0})";
  auto bad = Load(dir, "robots:\n  - {id: a, adapter: sim, detection_curve: '" +
                           (dir.path() / "bad.json").string() + "'}\n");
  EXPECT_NE(bad.status().message().find("a probability in [0, 1]"), std::string::npos)
      << bad.status().message();
}

TEST(ConfigTest, ReadsTheSimulatedCameraIn3DAndObjectsOnLevels) {
  TempDir dir;
  auto config = Load(dir,
                     "robots:\n"
                     "  - id: a\n"
                     "    adapter: sim\n"
                     "    camera_height_m: 1.4\n"
                     "    camera_pitch_deg: [0, 60]\n"
                     "    camera_vertical_fov_deg: 50\n"
                     "    tilt_rps: 2\n"
                     "    objects: [{object: keys, xy: [7.7, 3.3], height_m: 1.1}, "
                     "{object: cup, xy: [1, 1]}]\n"
                     "  - {id: b, adapter: sim, camera_pitch_deg: 30}\n");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  const auto& a = config->robots[0].sim;
  EXPECT_DOUBLE_EQ(a.camera_height_m, 1.4);
  EXPECT_DOUBLE_EQ(a.camera_pitch_min_rad, 0);
  EXPECT_NEAR(a.camera_pitch_max_rad, M_PI / 3, 1e-12);
  EXPECT_NEAR(a.camera_vertical_fov_rad, 50 * M_PI / 180, 1e-12);
  EXPECT_DOUBLE_EQ(a.tilt_rps, 2);
  ASSERT_EQ(config->robots[0].objects.size(), 2u);
  EXPECT_EQ(config->robots[0].objects[0].height_m, 1.1);
  EXPECT_FALSE(config->robots[0].objects[1].height_m);
  const auto& b = config->robots[1].sim;
  EXPECT_NEAR(b.camera_pitch_min_rad, M_PI / 6, 1e-12);
  EXPECT_DOUBLE_EQ(b.camera_pitch_min_rad, b.camera_pitch_max_rad);
}

TEST(ConfigTest, ReadsADetectorAndItsCamera) {
  TempDir dir;
  auto config = Load(dir,
                     "robots:\n"
                     "  - {id: a, adapter: sim}\n"
                     "  - id: b\n"
                     "    adapter: sim\n"
                     "    detector: opencv\n"
                     "    camera: {height_m: 1.2, pitch_deg: 30, object_width_m: 0.15}\n"
                     "  - {id: c, adapter: remote, address: 'h:1', detector: opencv}\n"
                     "  - {id: d, adapter: remote, address: 'h:2', detector: category}\n"
                     "  - {id: e, adapter: remote, address: 'h:3', detector: combined}\n"
                     "models_dir: /opt/seekd/models\n"
                     "photo_retention_days: 7\nphoto_role: admin\n");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_EQ(config->robots[0].detector, "sim");
  EXPECT_EQ(config->robots[1].detector, "opencv");
  EXPECT_DOUBLE_EQ(config->robots[1].camera.height_m, 1.2);
  EXPECT_NEAR(config->robots[1].camera.pitch_rad, 30 * M_PI / 180, 1e-12);
  EXPECT_DOUBLE_EQ(config->robots[1].camera.object_width_m, 0.15);
  EXPECT_EQ(config->robots[2].detector, "opencv");
  EXPECT_EQ(config->robots[3].detector, "category");
  EXPECT_EQ(config->robots[4].detector, "combined");
  EXPECT_EQ(config->models_dir, "/opt/seekd/models");
  EXPECT_EQ(config->photo_retention_days, 7);
  EXPECT_EQ(config->photo_role, "admin");
}

}  // namespace
}  // namespace seekd::server
