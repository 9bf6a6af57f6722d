#pragma once
// What every driver executable does around its DriverService: serve it (TLS when given a
// certificate) until SIGINT or SIGTERM, then stop the robot and shut down.

#include <string>

#include "seekd/driver/service.hpp"

namespace seekd::driver {

// Blocks SIGINT and SIGTERM in the calling thread and every thread started after it, so that
// ServeUntilSignalled's sigwait takes them. Call it first in main.
void BlockStopSignals();

// The log line "<name>: robot <id> listening on <listen> (port N)" tells a port 0 caller the
// port. Returns the process's exit code: 1 when it cannot listen, 0 after a signal.
int ServeUntilSignalled(DriverService& service, hw::RobotAdapter& robot, const std::string& name,
                        const std::string& robot_id, const std::string& listen,
                        const std::string& tls_cert, const std::string& tls_key);

}  // namespace seekd::driver
