#include "status_guard.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <string>

#include "seekd/core/log.hpp"

namespace seekd::server {
namespace {

using grpc::experimental::InterceptionHookPoints;

class StatusGuard final : public grpc::experimental::Interceptor {
 public:
  explicit StatusGuard(grpc::experimental::ServerRpcInfo* info) : method_(info->method()) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    // A request that gRPC could not parse reaches this hook with no message.
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      Guard(methods);
    }
    if (!methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_MESSAGE)) {
      methods->Proceed();
      return;
    }
    if (methods->GetRecvMessage() == nullptr) unparsed_ = true;
    // A synchronous handler runs within Proceed, on this thread: its log lines name the method
    // (--log-format json). An asynchronous one's later steps run elsewhere and name none.
    log::SetMethod(method_);
    methods->Proceed();
    log::SetMethod("");
  }

 private:
  void Guard(grpc::experimental::InterceptorBatchMethods* methods) {
    grpc::Status status = methods->GetSendStatus();
    // gRPC answers a request it cannot parse with INTERNAL and no message; the commonest cause
    // is a string field whose bytes are not UTF-8, which proto3 refuses. It is the caller's.
    // (WatchSearch, asynchronous, takes raw bytes and refuses such a request itself.)
    if (status.error_code() == grpc::StatusCode::INTERNAL &&
        (unparsed_ || status.error_message().empty())) {
      methods->ModifySendStatus(grpc::Status(
          grpc::StatusCode::INVALID_ARGUMENT,
          std::string("the request to ") + method_ +
              " does not parse: a text field holds bytes that are not UTF-8, or the message is "
              "not this method's request; send text as UTF-8"));
      return;
    }
    if (status.error_code() == grpc::StatusCode::UNKNOWN) {
      SPDLOG_ERROR("{}: an exception escaped the handler ({}); answered INTERNAL", method_,
                   status.error_message());
      status = grpc::Status(grpc::StatusCode::INTERNAL,
                            std::string("seekd failed inside ") + method_ +
                                "; this is a bug: the server log has the details");
      methods->ModifySendStatus(status);
      return;
    }
    if (status.error_message().size() > kMaxStatusMessageBytes) {
      std::string cut = status.error_message().substr(0, kMaxStatusMessageBytes - 3) + "...";
      methods->ModifySendStatus(grpc::Status(status.error_code(), cut, status.error_details()));
    }
  }

  const char* method_;
  bool unparsed_ = false;
};

class StatusGuardFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    return new StatusGuard(info);
  }
};

class RpcMetrics final : public grpc::experimental::Interceptor {
 public:
  RpcMetrics(grpc::experimental::ServerRpcInfo* info, Metrics& metrics)
      : method_(info->method()), metrics_(metrics), arrived_(std::chrono::steady_clock::now()) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      const std::chrono::duration<double> took = std::chrono::steady_clock::now() - arrived_;
      metrics_.RpcAnswered(method_, methods->GetSendStatus().error_code(), took.count());
    }
    methods->Proceed();
  }

 private:
  const char* method_;
  Metrics& metrics_;
  std::chrono::steady_clock::time_point arrived_;
};

class RpcMetricsFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit RpcMetricsFactory(Metrics& metrics) : metrics_(metrics) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    return new RpcMetrics(info, metrics_);
  }

 private:
  Metrics& metrics_;
};

}  // namespace

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeStatusGuardFactory() {
  return std::make_unique<StatusGuardFactory>();
}

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeRpcMetricsFactory(
    Metrics& metrics) {
  return std::make_unique<RpcMetricsFactory>(metrics);
}

}  // namespace seekd::server
