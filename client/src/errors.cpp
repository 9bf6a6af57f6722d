#include "errors.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>

namespace seekd::client {

bool ReadFile(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << "seekctl: cannot read '" << path << "'\n";
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  *out = s.str();
  return true;
}

int Fail(const grpc::Status& status, const std::string& server) {
  // seekd says UNAVAILABLE of a robot whose driver is down ("robot 'x' is unavailable: ...");
  // any other UNAVAILABLE is the connection to seekd itself.
  if (status.error_code() == grpc::StatusCode::UNAVAILABLE &&
      status.error_message().rfind("robot '", 0) != 0) {
    std::cerr << "seekctl: cannot reach seekd at " << server << ": " << status.error_message()
              << "\n";
    return 3;
  }
  static const char* kNames[] = {"OK",
                                 "CANCELLED",
                                 "UNKNOWN",
                                 "INVALID_ARGUMENT",
                                 "DEADLINE_EXCEEDED",
                                 "NOT_FOUND",
                                 "ALREADY_EXISTS",
                                 "PERMISSION_DENIED",
                                 "RESOURCE_EXHAUSTED",
                                 "FAILED_PRECONDITION",
                                 "ABORTED",
                                 "OUT_OF_RANGE",
                                 "UNIMPLEMENTED",
                                 "INTERNAL",
                                 "UNAVAILABLE",
                                 "DATA_LOSS",
                                 "UNAUTHENTICATED"};
  const int code = static_cast<int>(status.error_code());
  std::cerr << "seekctl: " << (code >= 0 && code < 17 ? kNames[code] : "UNKNOWN") << ": "
            << status.error_message() << "\n";
  if (status.error_code() == grpc::StatusCode::UNAUTHENTICATED) {
    std::cerr << "seekctl: give a valid token with --token or SEEKD_TOKEN (an admin makes one "
                 "with 'seekctl token create NAME --role ROLE')\n";
    return 5;
  }
  if (status.error_code() == grpc::StatusCode::PERMISSION_DENIED) {
    std::cerr << "seekctl: this token's role may not do that; ask an admin for one that may\n";
    return 6;
  }
  return 1;
}

std::unique_ptr<grpc::ClientContext> CallContext(double timeout_s) {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::milliseconds(static_cast<long>(timeout_s * 1000)));
  return ctx;
}

}  // namespace seekd::client
