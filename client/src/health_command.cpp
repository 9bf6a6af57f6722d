#include "health_command.hpp"

#include <chrono>
#include <iostream>

#include "errors.hpp"
#include "grpc/health/v1/health.grpc.pb.h"

namespace seekd::client {
namespace {

using grpc::health::v1::HealthCheckResponse;

const char* StatusWord(HealthCheckResponse::ServingStatus status) {
  switch (status) {
    case HealthCheckResponse::SERVING:
      return "SERVING";
    case HealthCheckResponse::NOT_SERVING:
      return "NOT_SERVING";
    case HealthCheckResponse::SERVICE_UNKNOWN:
      return "SERVICE_UNKNOWN";
    default:
      return "UNKNOWN";
  }
}

int CheckHealth(const std::shared_ptr<grpc::Channel>& channel, const std::string& server,
                const std::string& service, double timeout_s) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<long>(timeout_s * 1000)));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  HealthCheckResponse response;
  const auto status = grpc::health::v1::Health::NewStub(channel)->Check(&ctx, request, &response);
  if (!status.ok()) return Fail(status, server);
  std::cout << StatusWord(response.status()) << "\n";
  return response.status() == HealthCheckResponse::SERVING ? 0 : 1;
}

}  // namespace

void RegisterHealthCommand(CLI::App& app, std::function<std::shared_ptr<grpc::Channel>()> channel,
                           const std::string& server, const double& timeout_s,
                           std::function<int()>& command) {
  auto* health = app.add_subcommand(
      "health", "Ask seekd's gRPC health service; exit 0 only when it is SERVING");
  auto service = std::make_shared<std::string>();
  health->add_option("--service", *service,
                     "A service to ask about, e.g. seekd.v1.SearchService (default: the server)");
  health->callback([&command, channel, &server, &timeout_s, service] {
    command = [channel, &server, &timeout_s, service] {
      return CheckHealth(channel(), server, *service, timeout_s);
    };
  });
}

}  // namespace seekd::client
