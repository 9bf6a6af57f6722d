#pragma once
// How seekctl makes a call and reports a failed one.

#include <grpcpp/client_context.h>
#include <grpcpp/support/status.h>

#include <memory>
#include <string>

namespace seekd::client {

// Prints the server's status and message on stderr; returns the exit code: 3 when seekd cannot
// be reached, 5 for UNAUTHENTICATED (no valid token), 6 for PERMISSION_DENIED (the token's role
// is too low), 1 for any other refusal.
int Fail(const grpc::Status& status, const std::string& server);

// A call's context with a deadline timeout_s from now.
std::unique_ptr<grpc::ClientContext> CallContext(double timeout_s);

// Reads a whole file; prints "seekctl: cannot read 'PATH'" on stderr and returns false if not.
bool ReadFile(const std::string& path, std::string* out);

}  // namespace seekd::client
