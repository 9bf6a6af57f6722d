#pragma once
// The HTTP side of seekd: the caregiver app's files, the gRPC API as JSON in the
// Connect protocol's unary form (POST /seekd.v1.SearchService/StartSearch, errors as
// {code, message} with Connect's HTTP status), and WatchSearch as Server-Sent Events. Every call
// is passed on to seekd's own gRPC services through an in-process channel, after the same token
// check the gRPC port runs: one API, one set of handlers, one access table.

#include <grpcpp/server.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "seekd/core/status.hpp"
#include "seekd/server/auth.hpp"

namespace seekd::server {

struct HttpOptions {
  std::string listen;              // host:port; port 0 picks a free one
  std::filesystem::path tls_cert;  // with tls_key: HTTPS
  std::filesystem::path tls_key;
  std::filesystem::path tls_client_ca;  // mutual TLS: clients present a certificate it signed
  // The token check of the gRPC port; null when seekd runs with no access control at all.
  std::shared_ptr<AuthProcessor> auth;
  int max_body_bytes = 16 << 20;
  // An event stream with nothing to say this long gets an SSE comment, so that proxies keep it
  // open and a browser that has gone is noticed (the write fails) while its search is idle.
  std::chrono::milliseconds heartbeat{15000};
};

class HttpGateway {
 public:
  // Binds and starts serving on a thread of its own. UNAVAILABLE when the address cannot be
  // bound, INVALID_ARGUMENT for a bad address or unreadable TLS files.
  [[nodiscard]] static Result<std::unique_ptr<HttpGateway>> Start(const HttpOptions& options,
                                                                  grpc::Server& grpc_server);
  ~HttpGateway();
  HttpGateway(const HttpGateway&) = delete;
  HttpGateway& operator=(const HttpGateway&) = delete;

  int port() const;
  // Ends open event streams and stops listening. Safe to call more than once.
  void Stop();

 private:
  struct Impl;
  explicit HttpGateway(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace seekd::server
