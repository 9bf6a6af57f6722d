#include "http_gateway.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/util/json_util.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <httplib.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <condition_variable>
#include <future>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "seekd/core/address.hpp"
#include "seekd/v1/operations.pb.h"
#include "seekd/v1/search.grpc.pb.h"
#include "status_mapping.hpp"
#include "web_assets.hpp"

namespace seekd::server {

namespace {

namespace pb = google::protobuf;

constexpr std::string_view kPackage = "seekd.v1.";
constexpr auto kUnaryDeadline = std::chrono::seconds(60);

// The Connect protocol's name and HTTP status for each gRPC code (connectrpc.com/docs/protocol).
struct ConnectCode {
  const char* name;
  int http;
};
ConnectCode ToConnect(grpc::StatusCode code) {
  static const std::array<ConnectCode, 17> table{{
      {"ok", 200},
      {"canceled", 499},
      {"unknown", 500},
      {"invalid_argument", 400},
      {"deadline_exceeded", 504},
      {"not_found", 404},
      {"already_exists", 409},
      {"permission_denied", 403},
      {"resource_exhausted", 429},
      {"failed_precondition", 400},
      {"aborted", 409},
      {"out_of_range", 400},
      {"unimplemented", 501},
      {"internal", 500},
      {"unavailable", 503},
      {"data_loss", 500},
      {"unauthenticated", 401},
  }};
  const auto i = static_cast<size_t>(code);
  return i < table.size() ? table[i] : table[2];
}

// Connect's error body: {"code": "not_found", "message": "..."}.
std::string ErrorJson(const grpc::Status& status) {
  const nlohmann::json body{{"code", ToConnect(status.error_code()).name},
                            {"message", status.error_message()}};
  return body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void WriteError(httplib::Response& res, const grpc::Status& status) {
  res.status = ToConnect(status.error_code()).http;
  res.set_content(ErrorJson(status), "application/json");
}

grpc::Status Refused(grpc::StatusCode code, std::string message) {
  return grpc::Status(code, std::move(message));
}

std::string Bearer(const httplib::Request& req) { return req.get_header_value("Authorization"); }

// On a loopback port, a request must name a loopback host: a web page whose own name an
// attacker points at 127.0.0.1 (DNS rebinding) would otherwise be same-origin with seekd.
bool LoopbackHost(std::string_view header) {
  std::string_view name = header;
  if (!name.empty() && name.front() == '[') {
    name = name.substr(0, name.find(']') + 1);
  } else {
    name = name.substr(0, name.find(':'));
  }
  return name == "localhost" || name == "[::1]" || name.rfind("127.", 0) == 0;
}

std::string ToJson(const pb::Message& message) {
  pb::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  std::string out;
  (void)pb::util::MessageToJsonString(message, &out, options);
  return out;
}

std::string Concat(const grpc::ByteBuffer& buffer) {
  std::vector<grpc::Slice> slices;
  (void)buffer.Dump(&slices);
  std::string out;
  for (const auto& s : slices) out.append(reinterpret_cast<const char*>(s.begin()), s.size());
  return out;
}

}  // namespace

// An open event stream: its gRPC call and the browser's side, written under `write` by the
// stream's own thread and by the heartbeat; `sink` is null once the stream has ended.
struct OpenStream {
  grpc::ClientContext context;
  std::mutex write;
  httplib::DataSink* sink = nullptr;
  std::chrono::steady_clock::time_point last_write = std::chrono::steady_clock::now();

  // False when the browser has gone.
  bool Write(const std::string& frame) {
    std::lock_guard lock(write);
    if (sink == nullptr || !sink->write(frame.data(), frame.size())) return false;
    last_write = std::chrono::steady_clock::now();
    return true;
  }
};

struct HttpGateway::Impl {
  HttpOptions options;
  std::unique_ptr<httplib::Server> http;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<grpc::GenericStub> stub;
  std::unique_ptr<v1::SearchService::Stub> searches;
  std::thread thread;
  int port = 0;
  std::mutex mutex;
  std::set<std::shared_ptr<OpenStream>> streams;  // cancelled by Stop
  bool stopping = false;
  std::once_flag stop_once;
  std::jthread heartbeat;

  grpc::Status Authorise(const std::string& method, const std::string& bearer);
  grpc::Status Call(const std::string& path, const std::string& bearer, const pb::Message& request,
                    pb::Message& reply);
  void Unary(const httplib::Request& req, httplib::Response& res);
  void Scrape(const httplib::Request& req, httplib::Response& res);
  void Watch(const httplib::Request& req, httplib::Response& res);
  bool StreamEvents(const std::string& bearer, const v1::WatchSearchRequest& request,
                    httplib::DataSink& sink);
  std::shared_ptr<OpenStream> Open(const std::string& bearer, httplib::DataSink& sink);
  void Close(const std::shared_ptr<OpenStream>& stream);
  void Heartbeats(std::stop_token stop);
};

// The gRPC port's own check, on the same table, tokens and failure limit.
grpc::Status HttpGateway::Impl::Authorise(const std::string& method, const std::string& bearer) {
  if (!options.auth) return grpc::Status::OK;
  grpc::AuthMetadataProcessor::InputMetadata metadata;
  metadata.emplace(":path", method);
  if (!bearer.empty()) metadata.emplace("authorization", bearer);
  grpc::AuthMetadataProcessor::OutputMetadata consumed, response;
  return options.auth->Process(metadata, nullptr, &consumed, &response);
}

namespace {

// The method's request from the body's JSON; INVALID_ARGUMENT naming the field otherwise.
Result<std::unique_ptr<pb::Message>> ParseRequest(const pb::MethodDescriptor& method,
                                                  const std::string& body) {
  auto* factory = pb::MessageFactory::generated_factory();
  std::unique_ptr<pb::Message> request(factory->GetPrototype(method.input_type())->New());
  const auto parsed = pb::util::JsonStringToMessage(body.empty() ? "{}" : body, request.get());
  if (!parsed.ok()) {
    return Status::InvalidArgument("the request is not a valid " + method.input_type()->name() +
                                   ": " + std::string(parsed.message()));
  }
  return request;
}

}  // namespace

// One unary call through the in-process channel, with the caller's token in its metadata.
grpc::Status HttpGateway::Impl::Call(const std::string& path, const std::string& bearer,
                                     const pb::Message& request, pb::Message& reply) {
  grpc::ClientContext context;
  if (!bearer.empty()) context.AddMetadata("authorization", bearer);
  context.set_deadline(std::chrono::system_clock::now() + kUnaryDeadline);
  const std::string bytes = request.SerializeAsString();
  grpc::Slice slice(bytes);
  grpc::ByteBuffer in(&slice, 1), out;
  std::promise<grpc::Status> done;
  stub->UnaryCall(&context, path, grpc::StubOptions(), &in, &out,
                  [&done](grpc::Status s) { done.set_value(std::move(s)); });
  const grpc::Status status = done.get_future().get();
  if (!status.ok()) return status;
  if (!reply.ParseFromString(Concat(out)))
    return Refused(grpc::StatusCode::INTERNAL, "seekd's reply did not parse");
  return grpc::Status::OK;
}

// POST /seekd.v1.<Service>/<Method> with a JSON body: Connect's unary call.
void HttpGateway::Impl::Unary(const httplib::Request& req, httplib::Response& res) {
  const std::string service = req.matches[1], name = req.matches[2];
  const pb::MethodDescriptor* method = pb::DescriptorPool::generated_pool()->FindMethodByName(
      std::string(kPackage) + service + "." + name);
  if (method == nullptr || method->client_streaming() || method->server_streaming()) {
    return WriteError(res,
                      Refused(grpc::StatusCode::UNIMPLEMENTED,
                              "seekd has no unary method " + service + "/" + name +
                                  (method ? " (it streams: GET it as text/event-stream)" : "")));
  }
  const std::string type = req.get_header_value("Content-Type");
  if (type.rfind("application/json", 0) != 0) {
    WriteError(res, Refused(grpc::StatusCode::INVALID_ARGUMENT,
                            "send the request as JSON (Content-Type: application/json), not '" +
                                type + "'"));
    res.status = 415;
    return;
  }
  const std::string path = "/" + std::string(kPackage) + service + "/" + name;
  if (grpc::Status s = Authorise(path, Bearer(req)); !s.ok()) return WriteError(res, s);
  auto request = ParseRequest(*method, req.body);
  if (!request.ok()) return WriteError(res, ToGrpc(request.status()));
  std::unique_ptr<pb::Message> reply(
      pb::MessageFactory::generated_factory()->GetPrototype(method->output_type())->New());
  if (grpc::Status s = Call(path, Bearer(req), **request, *reply); !s.ok())
    return WriteError(res, s);
  res.set_content(ToJson(*reply), "application/json");
}

// GET /metrics: GetMetrics's text, for Prometheus to scrape, the token checked as for the RPC.
void HttpGateway::Impl::Scrape(const httplib::Request& req, httplib::Response& res) {
  const std::string path = "/seekd.v1.OperationsService/GetMetrics";
  if (grpc::Status s = Authorise(path, Bearer(req)); !s.ok()) return WriteError(res, s);
  v1::MetricsText metrics;
  if (grpc::Status s = Call(path, Bearer(req), v1::GetMetricsRequest(), metrics); !s.ok())
    return WriteError(res, s);
  res.set_content(metrics.text(), "text/plain; version=0.0.4; charset=utf-8");
}

// GET /seekd.v1.SearchService/WatchSearch?id=search-3[&after_sequence=N] as text/event-stream:
// each event's `id:` is its sequence, so a browser's Last-Event-ID resumes with no gap and no
// duplicate. The search is looked up first, so an unknown one is a plain 404, not a stream.
void HttpGateway::Impl::Watch(const httplib::Request& req, httplib::Response& res) {
  const std::string method = "/seekd.v1.SearchService/WatchSearch";
  const std::string bearer = Bearer(req);
  if (grpc::Status s = Authorise(method, bearer); !s.ok()) return WriteError(res, s);
  v1::WatchSearchRequest request;
  request.set_id(req.get_param_value("id"));
  const std::string after = req.has_header("Last-Event-ID") ? req.get_header_value("Last-Event-ID")
                                                            : req.get_param_value("after_sequence");
  if (!after.empty()) {
    char* end = nullptr;
    const long long n = std::strtoll(after.c_str(), &end, 10);
    if (*end != '\0' || n < 0) {
      return WriteError(res, Refused(grpc::StatusCode::INVALID_ARGUMENT,
                                     "after_sequence / Last-Event-ID must be a sequence number, "
                                     "not '" +
                                         after + "'"));
    }
    request.set_after_sequence(n);
  }
  grpc::ClientContext context;
  if (!bearer.empty()) context.AddMetadata("authorization", bearer);
  context.set_deadline(std::chrono::system_clock::now() + kUnaryDeadline);
  v1::GetSearchRequest get;
  get.set_id(request.id());
  v1::Search search;
  if (grpc::Status s = searches->GetSearch(&context, get, &search); !s.ok())
    return WriteError(res, s);
  res.set_header("Cache-Control", "no-cache");
  res.set_chunked_content_provider("text/event-stream",
                                   [this, bearer, request](size_t, httplib::DataSink& sink) {
                                     StreamEvents(bearer, request, sink);
                                     sink.done();
                                     return true;
                                   });
}

// Passes the gRPC stream on, one SSE message per event; ends when the search has finished, the
// browser has gone (a write fails) or the gateway stops. A stream that ends in an error says so
// in an `error` event with {code, message}.
bool HttpGateway::Impl::StreamEvents(const std::string& bearer,
                                     const v1::WatchSearchRequest& request,
                                     httplib::DataSink& sink) {
  const std::shared_ptr<OpenStream> stream = Open(bearer, sink);
  if (!stream) return false;
  auto reader = searches->WatchSearch(&stream->context, request);
  v1::SearchEvent event;
  bool gone = false;
  while (reader->Read(&event)) {
    const std::string frame =
        "id: " + std::to_string(event.sequence()) + "\ndata: " + ToJson(event) + "\n\n";
    if (!stream->Write(frame)) {
      gone = true;
      stream->context.TryCancel();
      break;
    }
  }
  const grpc::Status status = reader->Finish();
  gone = gone || status.error_code() == grpc::StatusCode::CANCELLED;  // by the heartbeat
  if (!status.ok() && !gone) stream->Write("event: error\ndata: " + ErrorJson(status) + "\n\n");
  Close(stream);
  return status.ok();
}

// Registers a stream (null when the gateway is stopping).
std::shared_ptr<OpenStream> HttpGateway::Impl::Open(const std::string& bearer,
                                                    httplib::DataSink& sink) {
  auto stream = std::make_shared<OpenStream>();
  if (!bearer.empty()) stream->context.AddMetadata("authorization", bearer);
  stream->sink = &sink;
  std::lock_guard lock(mutex);
  if (stopping) return nullptr;
  streams.insert(stream);
  return stream;
}

void HttpGateway::Impl::Close(const std::shared_ptr<OpenStream>& stream) {
  {
    std::lock_guard lock(stream->write);
    stream->sink = nullptr;
  }
  std::lock_guard lock(mutex);
  streams.erase(stream);
}

// Every open stream that has written nothing for a heartbeat gets a comment; one whose browser
// has gone is cancelled, which ends its gRPC call and frees its worker.
void HttpGateway::Impl::Heartbeats(std::stop_token stop) {
  std::mutex wait;
  std::condition_variable_any tick;
  std::unique_lock lock(wait);
  const auto period = std::max(options.heartbeat / 4, std::chrono::milliseconds(10));
  while (!tick.wait_for(lock, stop, period, [&] { return stop.stop_requested(); })) {
    std::vector<std::shared_ptr<OpenStream>> open;
    {
      std::lock_guard guard(mutex);
      open.assign(streams.begin(), streams.end());
    }
    const auto due = std::chrono::steady_clock::now() - options.heartbeat;
    for (const auto& s : open) {
      bool quiet;
      {
        std::lock_guard guard(s->write);
        quiet = s->sink != nullptr && s->last_write <= due;
      }
      if (quiet && !s->Write(": keep-alive\n\n")) s->context.TryCancel();
    }
  }
}

namespace {

std::string MediaType(std::string_view path) {
  auto ends = [&](std::string_view tail) {
    return path.size() >= tail.size() && path.substr(path.size() - tail.size()) == tail;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  return "application/octet-stream";
}

// GET / and the app's files; 404 for anything else.
void ServeAsset(const httplib::Request& req, httplib::Response& res) {
  const std::string path = req.path == "/" ? "/index.html" : req.path;
  for (const WebAsset& a : WebAssets()) {
    if (a.path != path) continue;
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_content(std::string(a.body), MediaType(path));
    return;
  }
  WriteError(res, Refused(grpc::StatusCode::NOT_FOUND, "no page '" + path + "'"));
}

// "host:port", "[v6]:port"; INVALID_ARGUMENT otherwise.
Result<std::pair<std::string, int>> SplitAddress(const std::string& listen) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon + 1 == listen.size())
    return Status::InvalidArgument("--http-listen must be host:port, not '" + listen + "'");
  std::string host = listen.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  char* end = nullptr;
  const long port = std::strtol(listen.c_str() + colon + 1, &end, 10);
  if (*end != '\0' || port < 0 || port > 65535)
    return Status::InvalidArgument("--http-listen's port must be 0-65535, not in '" + listen + "'");
  return std::make_pair(host.empty() ? std::string("0.0.0.0") : host, static_cast<int>(port));
}

Result<std::unique_ptr<httplib::Server>> MakeHttpServer(const HttpOptions& options) {
  if (options.tls_cert.empty()) return std::make_unique<httplib::Server>();
  const std::string ca = options.tls_client_ca.string();
  auto https = std::make_unique<httplib::SSLServer>(
      options.tls_cert.c_str(), options.tls_key.c_str(), ca.empty() ? nullptr : ca.c_str());
  if (!https->is_valid()) {
    return Status::InvalidArgument("the HTTPS port cannot use the certificate '" +
                                   options.tls_cert.string() + "' and key '" +
                                   options.tls_key.string() + "'");
  }
  return std::unique_ptr<httplib::Server>(std::move(https));
}

}  // namespace

HttpGateway::HttpGateway(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

HttpGateway::~HttpGateway() { Stop(); }

Result<std::unique_ptr<HttpGateway>> HttpGateway::Start(const HttpOptions& options,
                                                        grpc::Server& grpc_server) {
  SEEKD_ASSIGN_OR_RETURN(auto address, SplitAddress(options.listen));
  SEEKD_ASSIGN_OR_RETURN(auto made, MakeHttpServer(options));
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->http = std::move(made);
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(options.max_body_bytes * 2);
  args.SetMaxSendMessageSize(options.max_body_bytes * 2);
  impl->channel = grpc_server.InProcessChannel(args);
  impl->stub = std::make_unique<grpc::GenericStub>(impl->channel);
  impl->searches = v1::SearchService::NewStub(impl->channel);
  Impl* self = impl.get();
  auto& http = *impl->http;
  http.set_payload_max_length(static_cast<size_t>(options.max_body_bytes));
  // Each open event stream holds a worker; the default pool has 8.
  http.new_task_queue = [] { return new httplib::ThreadPool(64); };
  http.Post(R"(/seekd\.v1\.(\w+)/(\w+))",
            [self](const httplib::Request& req, httplib::Response& res) { self->Unary(req, res); });
  http.Get("/seekd.v1.SearchService/WatchSearch",
           [self](const httplib::Request& req, httplib::Response& res) { self->Watch(req, res); });
  http.Get("/metrics",
           [self](const httplib::Request& req, httplib::Response& res) { self->Scrape(req, res); });
  http.Get(R"(/[\w.-]*)", ServeAsset);
  if (IsLoopbackAddress(options.listen)) {
    http.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
      if (LoopbackHost(req.get_header_value("Host")))
        return httplib::Server::HandlerResponse::Unhandled;
      WriteError(res, Refused(grpc::StatusCode::PERMISSION_DENIED,
                              "this port serves loopback names only (localhost, 127.0.0.1), not '" +
                                  req.get_header_value("Host") + "'"));
      return httplib::Server::HandlerResponse::Handled;
    });
  }
  const auto& [host, port] = address;
  impl->port =
      port == 0 ? http.bind_to_any_port(host) : (http.bind_to_port(host, port) ? port : -1);
  if (impl->port <= 0) {
    return Status::Unavailable("cannot listen for HTTP on '" + options.listen +
                               "' (address in use or not valid?)");
  }
  impl->thread = std::thread([self] { self->http->listen_after_bind(); });
  impl->heartbeat = std::jthread([self](std::stop_token stop) { self->Heartbeats(stop); });
  SPDLOG_INFO("seekd serves the web app and JSON API on {}://{}:{}",
              options.tls_cert.empty() ? "http" : "https", host, impl->port);
  return std::unique_ptr<HttpGateway>(new HttpGateway(std::move(impl)));
}

int HttpGateway::port() const { return impl_->port; }

void HttpGateway::Stop() {
  std::call_once(impl_->stop_once, [this] {
    {
      std::lock_guard lock(impl_->mutex);
      impl_->stopping = true;
      for (const auto& s : impl_->streams) s->context.TryCancel();
    }
    impl_->heartbeat.request_stop();
    if (impl_->heartbeat.joinable()) impl_->heartbeat.join();
    impl_->http->stop();
    if (impl_->thread.joinable()) impl_->thread.join();
  });
}

}  // namespace seekd::server
