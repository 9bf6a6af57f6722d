#pragma once
// The one place where seekd::Status becomes grpc::Status.

#include <grpcpp/support/status.h>

#include "seekd/core/status.hpp"

namespace seekd::server {

grpc::Status ToGrpc(const Status& status);

}  // namespace seekd::server
