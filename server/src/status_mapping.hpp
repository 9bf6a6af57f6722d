#pragma once
// The one place where seekd::Status becomes grpc::Status.

#include <grpcpp/support/status.h>

#include "seekd/core/status.hpp"

namespace seekd::server {

grpc::Status ToGrpc(const Status& status);

}  // namespace seekd::server

// SEEKD_ASSIGN_OR_RETURN and SEEKD_RETURN_IF_ERROR for a gRPC handler: a failure returns from
// it as the grpc::Status ToGrpc makes.
#define SEEKD_GRPC_ASSIGN_OR_RETURN(lhs, ...) \
  SEEKD_GRPC_ASSIGN_OR_RETURN_(SEEKD_STATUS_CONCAT_(seekd_result_, __LINE__), lhs, __VA_ARGS__)
#define SEEKD_GRPC_ASSIGN_OR_RETURN_(result, lhs, ...)               \
  auto result = (__VA_ARGS__);                                       \
  if (!result.ok()) return ::seekd::server::ToGrpc(result.status()); \
  lhs = std::move(result).value()
#define SEEKD_GRPC_RETURN_IF_ERROR(expr)                                    \
  do {                                                                      \
    ::seekd::Status seekd_status_ = (expr);                                 \
    if (!seekd_status_.ok()) return ::seekd::server::ToGrpc(seekd_status_); \
  } while (false)

namespace seekd::server {}  // namespace seekd::server
