#pragma once
// The simulated robot the service tests drive on the reference arena: noise off, at the arena
// scenarios' start pose, with the glasses and the keys where arena-scenarios.json's first
// configuration puts them.

#include "seekd/server/robots.hpp"

namespace seekd::testing {

inline server::RobotConfig ArenaSimRobot() {
  server::RobotConfig robot;
  robot.id = "sim-1";
  robot.adapter = "sim";
  robot.sim.noise = false;
  robot.start = Pose2D{8.5, 6.5, 3.14159};
  robot.objects = {{"glasses", {0.55, 3.65}}, {"keys", {7.2, 3.3}}};
  return robot;
}

}  // namespace seekd::testing
