#pragma once
// The gRPC settings seekd serves with, in one place: seekd applies them, and so does the load
// study's baseline server (bench/load/baseline_server.cpp), so that the two differ only in the
// work seekd does per call (its interceptors, access checks, storage and caches).

#include <grpcpp/grpcpp.h>

namespace seekd::server {

// gRPC's sync server lets at most two threads wait for calls by default: under concurrent calls
// every thread that finishes one beyond those exits and a new one is made for the next
// (thousands a second). Letting more wait keeps them.
inline constexpr int kMaxWaitingThreads = 32;

// Largest message seekd takes or sends by default, bytes (a map image travels in one message).
inline constexpr int kDefaultMaxMessageBytes = 80 << 20;

// Process-wide, once, before the first server is built: the standard health service, server
// reflection, and Abseil's lock-order checks off (Debian's Abseil is built with its debug
// checks: every absl::Mutex gRPC takes would feed a lock-order graph, a tenth of a small
// call's CPU; seekd's own locks are std:: ones).
void ApplyProcessSettings();

// On each server builder: no SO_REUSEPORT (a taken port must be an error at start-up, not a
// second server sharing it silently), kMaxWaitingThreads waiting threads, and the largest
// message in either direction, bytes.
void ApplyBuilderSettings(grpc::ServerBuilder& builder, int max_message_bytes);

}  // namespace seekd::server
