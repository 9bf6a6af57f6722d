#pragma once
// How seekctl reports a failed call.

#include <grpcpp/support/status.h>

#include <string>

namespace seekd::client {

// Prints the server's status and message on stderr; returns the exit code: 3 when seekd cannot
// be reached, 5 for UNAUTHENTICATED (no valid token), 6 for PERMISSION_DENIED (the token's role
// is too low), 1 for any other refusal.
int Fail(const grpc::Status& status, const std::string& server);

// Reads a whole file; prints "seekctl: cannot read 'PATH'" on stderr and returns false if not.
bool ReadFile(const std::string& path, std::string* out);

}  // namespace seekd::client
