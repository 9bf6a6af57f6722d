#include "seekd/driver/serve.hpp"

#include <spdlog/spdlog.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

namespace seekd::driver {
namespace {

sigset_t StopSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  return signals;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::shared_ptr<grpc::ServerCredentials> Credentials(const std::string& cert,
                                                     const std::string& key) {
  if (cert.empty()) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({Slurp(key), Slurp(cert)});
  return grpc::SslServerCredentials(ssl);
}

}  // namespace

void BlockStopSignals() {
  const sigset_t signals = StopSignals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
}

int ServeUntilSignalled(DriverService& service, hw::RobotAdapter& robot, const std::string& name,
                        const std::string& robot_id, const std::string& listen,
                        const std::string& tls_cert, const std::string& tls_key) {
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(listen, Credentials(tls_cert, tls_key), &port);
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);  // a taken port is an error
  builder.RegisterService(&service);
  auto server = builder.BuildAndStart();
  if (!server || port == 0) {
    SPDLOG_ERROR("{}: cannot listen on {}", name, listen);
    return 1;
  }
  SPDLOG_INFO("{}: robot {} listening on {} (port {})", name, robot_id, listen, port);
  std::thread waiter([&] {
    const sigset_t signals = StopSignals();
    int signal = 0;
    sigwait(&signals, &signal);
    SPDLOG_INFO("{} received {}, stopping", name, signal == SIGINT ? "SIGINT" : "SIGTERM");
    (void)robot.Stop();
    server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  });
  server->Wait();
  waiter.join();
  return 0;
}

}  // namespace seekd::driver
