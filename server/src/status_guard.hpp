#pragma once
// The one place every RPC's final status passes through before it is sent (a gRPC server
// interceptor, so no handler can bypass it).

#include <grpcpp/support/server_interceptor.h>

#include <memory>

#include "seekd/server/metrics.hpp"

namespace seekd::server {

// Longest status message sent, in bytes: longer ones are cut (values quoted in full could make
// the trailers exceed gRPC's metadata limit, which turns any answer into RESOURCE_EXHAUSTED).
inline constexpr std::size_t kMaxStatusMessageBytes = 512;

// Makes the status-guard interceptor. It turns an UNKNOWN status, which only an exception that
// escaped a handler produces, into INTERNAL with an actionable message and one error log line
// naming the method, turns gRPC's INTERNAL for a request it could not parse (a string that is
// not UTF-8) into INVALID_ARGUMENT, and cuts over-long messages to kMaxStatusMessageBytes.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeStatusGuardFactory();

// Makes the interceptor that counts each RPC's final status (it goes after the status guard) and
// how long it took to answer, from its arrival, in `metrics`.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeRpcMetricsFactory(
    Metrics& metrics);

}  // namespace seekd::server
