#include "seekd/server/auth.hpp"

#include <openssl/crypto.h>
#include <openssl/rand.h>
#include <openssl/sha.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <vector>

#include "seekd/storage/records.hpp"
#include "seekd/v1/access.pb.h"
#include "seekd/v1/locations.pb.h"
#include "seekd/v1/maps.pb.h"
#include "seekd/v1/objects.pb.h"
#include "seekd/v1/operations.pb.h"
#include "seekd/v1/robots.pb.h"
#include "seekd/v1/search.pb.h"
#include "seekd/v1/tokens.pb.h"

namespace seekd::server {
namespace {

constexpr std::string_view kBearerPrefix = "seekd_";
// The method that shows detection photos: its least role is the server's photo_role.
constexpr std::string_view kPhotoMethod = "/seekd.v1.SearchService/GetDetectionImage";
constexpr std::size_t kSecretBytes = 32;

std::string Sha256(std::string_view bytes) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), digest);
  return std::string(reinterpret_cast<const char*>(digest), sizeof digest);
}

std::string Hex(std::string_view bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out += kDigits[c >> 4];
    out += kDigits[c & 15];
  }
  return out;
}

// "seekd_<row>_<64 hex>" -> ("tok-<row>", secret); nullopt when malformed.
std::optional<std::pair<std::string, std::string>> SplitBearer(std::string_view bearer) {
  if (bearer.substr(0, kBearerPrefix.size()) != kBearerPrefix) return std::nullopt;
  bearer.remove_prefix(kBearerPrefix.size());
  const auto sep = bearer.find('_');
  if (sep == std::string_view::npos || sep == 0 || sep > 18) return std::nullopt;
  const std::string_view row = bearer.substr(0, sep), secret = bearer.substr(sep + 1);
  const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  const auto hex = [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; };
  if (!std::all_of(row.begin(), row.end(), digit)) return std::nullopt;
  if (secret.size() != 2 * kSecretBytes || !std::all_of(secret.begin(), secret.end(), hex))
    return std::nullopt;
  return std::make_pair("tok-" + std::string(row), std::string(secret));
}

// "anonymous" is what the audit trail calls a caller without a token.
bool ValidTokenName(std::string_view name) {
  if (name.empty() || name.size() > 64 || name == "anonymous") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ||
           c == '@';
  });
}

// The token of the call's "authorization: Bearer <token>" entry: nullopt without the entry, ""
// when the entry is not of that form. Both gRPC metadata maps (the auth hook's, the handler's).
template <typename Metadata>
std::optional<std::string_view> BearerToken(const Metadata& metadata) {
  const auto header = metadata.find("authorization");
  if (header == metadata.end()) return std::nullopt;
  const std::string_view value(header->second.data(), header->second.size());
  constexpr std::string_view kScheme = "Bearer ";
  if (value.size() <= kScheme.size() || value.substr(0, kScheme.size()) != kScheme) return "";
  return value.substr(kScheme.size());
}

grpc::Status Refuse(const Status& s) {
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), s.message());
}

}  // namespace

std::string_view ToString(Role role) {
  switch (role) {
    case Role::kViewer:
      return "viewer";
    case Role::kOperator:
      return "operator";
    case Role::kAdmin:
      return "admin";
  }
  return "viewer";
}

std::optional<Role> ParseRole(std::string_view word) {
  for (Role r : {Role::kViewer, Role::kOperator, Role::kAdmin}) {
    if (ToString(r) == word) return r;
  }
  return std::nullopt;
}

namespace {

// The files that define seekd's services; naming a message of each links its descriptor in.
std::vector<const google::protobuf::FileDescriptor*> SeekdApiFiles() {
  return {v1::ImportMapRequest::descriptor()->file(),
          v1::ImportLocationsRequest::descriptor()->file(),
          v1::CreateObjectRequest::descriptor()->file(),
          v1::StartSearchRequest::descriptor()->file(),
          v1::ListRobotsRequest::descriptor()->file(),
          v1::CreateTokenRequest::descriptor()->file(),
          v1::GetMetricsRequest::descriptor()->file()};
}

std::optional<Role> FromProto(v1::Role role) {
  switch (role) {
    case v1::VIEWER:
      return Role::kViewer;
    case v1::OPERATOR:
      return Role::kOperator;
    case v1::ADMIN:
      return Role::kAdmin;
    default:
      return std::nullopt;
  }
}

// One entry per rpc of `file` that names its least role; an rpc without one gets no entry, so
// every call to it is refused (and AccessTableTest fails for it).
void AddMethods(const google::protobuf::FileDescriptor& file,
                std::map<std::string, MethodAccess, std::less<>>& table) {
  for (int s = 0; s < file.service_count(); ++s) {
    const auto& service = *file.service(s);
    for (int m = 0; m < service.method_count(); ++m) {
      const auto& method = *service.method(m);
      const v1::Access& access = method.options().GetExtension(v1::access);
      const auto least = FromProto(access.least_role());
      if (!least) continue;
      table["/" + service.full_name() + "/" + method.name()] = {least, access.mutating()};
    }
  }
}

}  // namespace

const std::map<std::string, MethodAccess, std::less<>>& AccessTable() {
  static const auto table = [] {
    std::map<std::string, MethodAccess, std::less<>> out = {
        {"/grpc.health.v1.Health/Check", {std::nullopt, false}},
        {"/grpc.health.v1.Health/Watch", {std::nullopt, false}},
        {"/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", {Role::kViewer, false}},
    };
    for (const auto* file : SeekdApiFiles()) AddMethods(*file, out);
    return out;
  }();
  return table;
}

Result<NewToken> CreateToken(storage::Database& db, std::string_view name, Role role) {
  if (!ValidTokenName(name)) {
    return Status::InvalidArgument("token name " + Quoted(name) +
                                   " must be 1-64 letters, digits or - _ . @, and not 'anonymous'");
  }
  unsigned char secret[kSecretBytes];
  if (RAND_bytes(secret, sizeof secret) != 1) {
    return Status::Internal("the system's random generator failed; no token was made");
  }
  const std::string hex = Hex(std::string_view(reinterpret_cast<char*>(secret), sizeof secret));
  auto record = storage::TokenRepository(db).Create(name, ToString(role), Sha256(hex));
  OPENSSL_cleanse(secret, sizeof secret);
  if (!record.ok()) return record.status();
  const std::string row = record->id.substr(4);  // "tok-N" -> "N"
  return NewToken{*record, std::string(kBearerPrefix) + row + "_" + hex};
}

Status TokenRegistry::Load() {
  SEEKD_ASSIGN_OR_RETURN(auto all, storage::TokenRepository(db_).List());
  std::scoped_lock lock(mutex_);
  by_id_.clear();
  for (const auto& t : all) {
    by_id_[t.id] = {t.name, ParseRole(t.role).value_or(Role::kViewer), t.secret_sha256,
                    !t.revoked_at.empty()};
  }
  return Status::Ok();
}

Result<Caller> TokenRegistry::Authenticate(std::string_view bearer) {
  const auto parts = SplitBearer(bearer);
  if (!parts) {
    return Status(StatusCode::kUnauthenticated,
                  "the token is malformed (expected seekd_<n>_<64 hex digits>)");
  }
  const std::string hash = Sha256(parts->second);
  std::scoped_lock lock(mutex_);
  const auto it = by_id_.find(parts->first);
  // Compared in constant time, so the time taken says nothing about how much matched.
  if (it == by_id_.end() || it->second.secret_sha256.size() != hash.size() ||
      CRYPTO_memcmp(it->second.secret_sha256.data(), hash.data(), hash.size()) != 0) {
    return Status(StatusCode::kUnauthenticated, "the token is not known to this seekd");
  }
  if (it->second.revoked) {
    return Status(StatusCode::kUnauthenticated,
                  "token " + Quoted(it->second.name) + " has been revoked");
  }
  used_.insert(it->first);
  return Caller{it->first, it->second.name, it->second.role};
}

Caller TokenRegistry::CallerOf(const grpc::ServerContextBase& context) {
  if (const auto token = BearerToken(context.client_metadata()); token && !token->empty()) {
    auto caller = Authenticate(*token);
    if (caller.ok()) return *caller;
  }
  return Caller{"", "anonymous", anonymous_.value_or(Role::kAdmin)};
}

Result<NewToken> TokenRegistry::Create(std::string_view name, Role role) {
  SEEKD_ASSIGN_OR_RETURN(auto made, CreateToken(db_, name, role));
  std::scoped_lock lock(mutex_);
  by_id_[made.record.id] = {made.record.name, role, made.record.secret_sha256, false};
  return made;
}

Result<storage::TokenRecord> TokenRegistry::Revoke(std::string_view reference) {
  SEEKD_ASSIGN_OR_RETURN(auto revoked, storage::TokenRepository(db_).Revoke(reference));
  {
    std::scoped_lock lock(mutex_);
    by_id_[revoked.id].revoked = true;
  }
  if (on_revoke_) on_revoke_();
  return revoked;
}

Result<std::vector<storage::TokenRecord>> TokenRegistry::List() {
  FlushLastUsed(true);
  return storage::TokenRepository(db_).List();
}

bool TokenRegistry::IsRevoked(const std::string& token_id) const {
  if (token_id.empty()) return false;
  std::scoped_lock lock(mutex_);
  const auto it = by_id_.find(token_id);
  return it == by_id_.end() || it->second.revoked;
}

void TokenRegistry::FlushLastUsed(bool now) {
  std::vector<std::string> ids;
  {
    std::scoped_lock lock(mutex_);
    const auto t = std::chrono::steady_clock::now();
    if (used_.empty() || (!now && t - flushed_ < std::chrono::minutes(1))) return;
    ids.assign(used_.begin(), used_.end());
    used_.clear();
    flushed_ = t;
  }
  if (Status s = storage::TokenRepository(db_).Touch(ids); !s.ok())
    SPDLOG_WARN("tokens: cannot record when they were last used: {}", s.message());
}

bool FailureLimiter::Allow(std::string_view method, std::string_view why) {
  std::scoped_lock lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (now - window_ >= std::chrono::minutes(1)) {
    if (suppressed_ > 0)
      SPDLOG_WARN("auth: {} more failed authentications in the last minute were refused unchecked",
                  suppressed_);
    window_ = now;
    count_ = suppressed_ = 0;
  }
  if (++count_ <= per_minute_) {
    SPDLOG_WARN("auth: refused {}: {}", method, why);
    return true;
  }
  if (suppressed_++ == 0)
    SPDLOG_WARN(
        "auth: more than {} failed authentications this minute; refusing bad tokens "
        "unchecked",
        per_minute_);
  return false;
}

bool FailureLimiter::Limited() {
  std::scoped_lock lock(mutex_);
  return count_ >= per_minute_ &&
         std::chrono::steady_clock::now() - window_ < std::chrono::minutes(1);
}

Result<Caller> AuthProcessor::Identify(const InputMetadata& metadata, std::string_view method) {
  const auto token = BearerToken(metadata);
  if (!token) {
    if (anonymous_) return Caller{"", "anonymous", *anonymous_};
    return Status(StatusCode::kUnauthenticated,
                  std::string(method) +
                      " needs a token: send 'authorization: Bearer <token>' (seekctl --token or "
                      "SEEKD_TOKEN; an admin makes one with 'seekctl token create')");
  }
  if (token->empty()) {
    return Status(StatusCode::kUnauthenticated,
                  "the authorization metadata must be 'Bearer <token>'");
  }
  const bool limited = limiter_.Limited();
  auto caller = tokens_.Authenticate(*token);
  if (!caller.ok() && limited) {
    // Past the limit a bad token is counted but not answered as such.
    limiter_.Allow(method, caller.status().message());
    return Status(StatusCode::kResourceExhausted,
                  "too many failed authentications; try again in a minute");
  }
  return caller;
}

grpc::Status AuthProcessor::Process(const InputMetadata& metadata, grpc::AuthContext*,
                                    OutputMetadata*, OutputMetadata*) {
  const auto path = metadata.find(":path");
  const std::string_view method = path == metadata.end()
                                      ? std::string_view()
                                      : std::string_view(path->second.data(), path->second.size());
  const auto& table = AccessTable();
  const auto access = table.find(method);
  if (access == table.end()) {
    return grpc::Status(grpc::StatusCode::UNIMPLEMENTED, "seekd has no method " + Quoted(method));
  }
  if (!access->second.least) return grpc::Status::OK;
  const Role least =
      method == kPhotoMethod ? std::max(photo_role_, *access->second.least) : *access->second.least;
  auto caller = Identify(metadata, method);
  if (!caller.ok()) {
    if (caller.status().code() == StatusCode::kUnauthenticated)
      limiter_.Allow(method, caller.status().message());
    return Refuse(caller.status());
  }
  if (caller->role < least) {
    SPDLOG_WARN("auth: {} ({}) may not call {}", caller->name, ToString(caller->role), method);
    return Refuse(Status(StatusCode::kPermissionDenied,
                         "token " + Quoted(caller->name) + " has role " +
                             std::string(ToString(caller->role)) + "; " + std::string(method) +
                             " needs " + std::string(ToString(least))));
  }
  return grpc::Status::OK;
}

namespace {

using grpc::experimental::InterceptionHookPoints;

class Audit final : public grpc::experimental::Interceptor {
 public:
  Audit(grpc::experimental::ServerRpcInfo* info, TokenRegistry& tokens)
      : info_(info), tokens_(tokens) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) Log(methods);
    methods->Proceed();
  }

 private:
  void Log(grpc::experimental::InterceptorBatchMethods* methods) {
    const auto& table = AccessTable();
    const auto access = table.find(std::string_view(info_->method()));
    if (access != table.end() && access->second.mutating) {
      const Caller caller = tokens_.CallerOf(*info_->server_context());
      const grpc::Status status = methods->GetSendStatus();
      SPDLOG_INFO("audit: method={} caller={} role={} outcome={}{}", info_->method(), caller.name,
                  ToString(caller.role), ToString(static_cast<StatusCode>(status.error_code())),
                  status.ok() ? "" : " message=" + Quoted(status.error_message(), 200));
    }
    tokens_.FlushLastUsed();
  }

  grpc::experimental::ServerRpcInfo* info_;
  TokenRegistry& tokens_;
};

class AuditFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit AuditFactory(TokenRegistry& tokens) : tokens_(tokens) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    return new Audit(info, tokens_);
  }

 private:
  TokenRegistry& tokens_;
};

}  // namespace

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeAuditFactory(
    TokenRegistry& tokens) {
  return std::make_unique<AuditFactory>(tokens);
}

}  // namespace seekd::server
