#include "access.hpp"

#include <google/protobuf/util/time_util.h>

#include <algorithm>
#include <chrono>
#include <iostream>

#include "errors.hpp"
#include "seekd/core/address.hpp"
#include "seekd/v1/tokens.grpc.pb.h"
#include "table.hpp"

namespace seekd::client {
namespace {

class BearerToken final : public grpc::MetadataCredentialsPlugin {
 public:
  explicit BearerToken(std::string token) : token_(std::move(token)) {}
  bool IsBlocking() const override { return false; }
  grpc::Status GetMetadata(grpc::string_ref, grpc::string_ref, const grpc::AuthContext&,
                           std::multimap<grpc::string, grpc::string>* metadata) override {
    metadata->insert({"authorization", "Bearer " + token_});
    return grpc::Status::OK;
  }

 private:
  std::string token_;
};

std::shared_ptr<grpc::ChannelCredentials> TlsCredentials(const AccessOptions& access,
                                                         std::string& error) {
  grpc::SslCredentialsOptions ssl;
  error = "the TLS files cannot be read";
  if (!access.tls_ca.empty() && !ReadFile(access.tls_ca, &ssl.pem_root_certs)) return {};
  if (access.tls_cert.empty() != access.tls_key.empty()) {
    error = "give both --tls-cert and --tls-key, or neither";
    return {};
  }
  if (!access.tls_cert.empty() && (!ReadFile(access.tls_cert, &ssl.pem_cert_chain) ||
                                   !ReadFile(access.tls_key, &ssl.pem_private_key))) {
    return {};
  }
  error.clear();
  return grpc::SslCredentials(ssl);
}

std::string Time(const google::protobuf::Timestamp& t) {
  if (t.seconds() == 0 && t.nanos() == 0) return "-";
  return google::protobuf::util::TimeUtil::ToString(t).substr(0, 19);
}

void PrintTokens(const std::vector<v1::Token>& tokens) {
  Table t({"ID", "NAME", "ROLE", "CREATED", "LAST USED", "REVOKED"});
  for (const auto& k : tokens) {
    std::string role = v1::Role_Name(k.role());
    for (auto& c : role) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    t.AddRow({k.id(), k.name(), role, Time(k.create_time()), Time(k.last_use_time()),
              Time(k.revoke_time())});
  }
  t.Print(std::cout);
}

}  // namespace

void AddAccessFlags(CLI::App& app, AccessOptions& access) {
  app.add_option("--token", access.token, "Access token (default: $SEEKD_TOKEN)")
      ->envname("SEEKD_TOKEN");
  app.add_option("--tls-ca", access.tls_ca, "CA certificate to trust (PEM): connect with TLS");
  app.add_option("--tls-cert", access.tls_cert, "Client certificate (PEM), for mutual TLS");
  app.add_option("--tls-key", access.tls_key, "Client private key (PEM), for mutual TLS");
  app.add_option("--tls-server-name", access.tls_server_name,
                 "Name to expect in the server's certificate (default: the --server host)");
}

std::shared_ptr<grpc::ChannelCredentials> ChannelCredentials(const AccessOptions& access,
                                                             const std::string& server,
                                                             std::string& error) {
  const bool tls = !access.tls_ca.empty() || !access.tls_cert.empty();
  const bool printable = std::all_of(access.token.begin(), access.token.end(),
                                     [](char c) { return c > ' ' && c < 127; });
  if (!printable) {
    error = "the token has spaces or characters a header cannot carry; pass it as printed";
    return {};
  }
  std::shared_ptr<grpc::ChannelCredentials> channel;
  if (tls) {
    channel = TlsCredentials(access, error);
    if (!channel) return {};
  } else if (access.token.empty()) {
    return grpc::InsecureChannelCredentials();
  } else if (IsLoopbackAddress(server)) {
    channel = grpc::experimental::LocalCredentials(server.rfind("unix:", 0) == 0 ? UDS : LOCAL_TCP);
  } else {
    error = "a token is not sent in plain text to " + server + "; connect with TLS (--tls-ca)";
    return {};
  }
  if (access.token.empty()) return channel;
  return grpc::CompositeChannelCredentials(
      channel, grpc::MetadataCredentialsFromPlugin(std::make_unique<BearerToken>(access.token)));
}

namespace {

struct TokenArgs {
  std::string name, role = "viewer";
};

// What a token command needs to call seekd.
struct TokenCall {
  std::function<std::shared_ptr<grpc::Channel>()> channel;
  const std::string& server;
  const double& timeout_s;
};

int CreateToken(const TokenCall& call, const TokenArgs& args) {
  v1::CreateTokenRequest request;
  request.set_name(args.name);
  v1::Role role = v1::VIEWER;
  std::string upper = args.role;
  for (auto& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  v1::Role_Parse(upper, &role);
  request.set_role(role);
  v1::CreateTokenResponse response;
  auto status = v1::TokenService::NewStub(call.channel())
                    ->CreateToken(CallContext(call.timeout_s).get(), request, &response);
  if (!status.ok()) return Fail(status, call.server);
  PrintTokens({response.token()});
  std::cerr << "the token (shown only now; keep it safe):\n";
  std::cout << response.secret() << "\n";
  return 0;
}

int ListTokens(const TokenCall& call) {
  v1::ListTokensResponse response;
  auto status =
      v1::TokenService::NewStub(call.channel())
          ->ListTokens(CallContext(call.timeout_s).get(), v1::ListTokensRequest(), &response);
  if (!status.ok()) return Fail(status, call.server);
  PrintTokens({response.tokens().begin(), response.tokens().end()});
  return 0;
}

int RevokeToken(const TokenCall& call, const TokenArgs& args) {
  v1::RevokeTokenRequest request;
  request.set_token(args.name);
  v1::Token response;
  auto status = v1::TokenService::NewStub(call.channel())
                    ->RevokeToken(CallContext(call.timeout_s).get(), request, &response);
  if (!status.ok()) return Fail(status, call.server);
  PrintTokens({response});
  return 0;
}

}  // namespace

void RegisterTokenCommands(CLI::App& app, std::function<std::shared_ptr<grpc::Channel>()> channel,
                           const std::string& server, const double& timeout_s,
                           std::function<int()>& command) {
  auto args = std::make_shared<TokenArgs>();
  auto call = std::make_shared<TokenCall>(TokenCall{std::move(channel), server, timeout_s});
  CLI::App* token = app.add_subcommand("token", "Access tokens (admin only)");
  token->require_subcommand(1);

  CLI::App* create = token->add_subcommand("create", "Make a token; it is printed only once");
  create->add_option("name", args->name, "Who or what it is for")->required();
  create->add_option("--role", args->role, "viewer, operator or admin")
      ->capture_default_str()
      ->check(CLI::IsMember({"viewer", "operator", "admin"}));
  create->callback([=, &command] { command = [=] { return CreateToken(*call, *args); }; });

  CLI::App* list = token->add_subcommand("list", "List tokens (never their secrets)");
  list->callback([=, &command] { command = [=] { return ListTokens(*call); }; });

  CLI::App* revoke = token->add_subcommand("revoke", "Revoke a token (id or name)");
  revoke->add_option("token", args->name, "Token id or name")->required();
  revoke->callback([=, &command] { command = [=] { return RevokeToken(*call, *args); }; });
}

}  // namespace seekd::client
