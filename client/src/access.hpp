#pragma once
// How seekctl reaches seekd safely: TLS (a CA to trust, and a client certificate for mutual TLS)
// and the bearer token sent with every call; and the `token` commands.

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

namespace seekd::client {

struct AccessOptions {
  std::string token;  // --token or SEEKD_TOKEN
  std::string tls_ca, tls_cert, tls_key, tls_server_name;
};

// Adds --token, --tls-ca, --tls-cert, --tls-key and --tls-server-name to `app`.
void AddAccessFlags(CLI::App& app, AccessOptions& access);

// The channel's credentials: TLS when a CA (or client certificate) is given; otherwise plain
// text, as gRPC's local credentials on a loopback address when there is a token to send (gRPC
// sends call credentials only over a channel it counts as secure). Empty, with `error` set, for
// a token that would travel in plain text to another host, or unreadable files.
std::shared_ptr<grpc::ChannelCredentials> ChannelCredentials(const AccessOptions& access,
                                                             const std::string& server,
                                                             std::string& error);

// Adds `token create|list|revoke` to `app`.
void RegisterTokenCommands(CLI::App& app, std::function<std::shared_ptr<grpc::Channel>()> channel,
                           const std::string& server, const double& timeout_s,
                           std::function<int()>& command);

}  // namespace seekd::client
