#pragma once
// Who may call what: roles, the one table of every RPC's least role, bearer tokens
// (random, stored only as a SHA-256) and the per-call check that runs before any handler.

#include <grpcpp/security/auth_metadata_processor.h>
#include <grpcpp/server_context.h>
#include <grpcpp/support/server_interceptor.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/storage/database.hpp"
#include "seekd/storage/token_repository.hpp"

namespace seekd::server {

enum class Role { kViewer = 1, kOperator = 2, kAdmin = 3 };
std::string_view ToString(Role role);
std::optional<Role> ParseRole(std::string_view word);

// What a method needs: nothing (health), or a token (or the anonymous role) of at least `least`.
// `mutating` methods are written to the audit log.
struct MethodAccess {
  std::optional<Role> least;
  bool mutating = false;
};
// Every RPC seekd serves, by its full name ("/seekd.v1.MapService/ImportMap").
const std::map<std::string, MethodAccess, std::less<>>& AccessTable();

// The caller of an RPC as the check found it.
struct Caller {
  std::string token_id;  // empty for anonymous
  std::string name = "anonymous";
  Role role = Role::kViewer;
};

struct NewToken {
  storage::TokenRecord record;
  std::string bearer;  // "seekd_<row>_<64 hex digits>": shown once, never stored
};

// Makes a token with 256 random bits and stores the SHA-256 of its secret. INVALID_ARGUMENT for
// a bad name; ALREADY_EXISTS for a name in use. Works offline (`seekd token create`).
[[nodiscard]] Result<NewToken> CreateToken(storage::Database& db, std::string_view name, Role role);

// The tokens in memory, for a check on every call without touching SQLite: loaded at start,
// kept current by TokenService (so a revocation holds from the next call on).
class TokenRegistry {
 public:
  // `anonymous`: the role of callers without a token, as the check lets them in.
  explicit TokenRegistry(storage::Database& db, std::optional<Role> anonymous = std::nullopt)
      : db_(db), anonymous_(anonymous) {}
  [[nodiscard]] Status Load();
  // UNAUTHENTICATED for a malformed, unknown or revoked token.
  [[nodiscard]] Result<Caller> Authenticate(std::string_view bearer);
  // Who made a call that the check let through, from its metadata (gRPC keeps auth-context
  // properties per connection, not per call, so the check's finding cannot be handed on).
  // Anonymous without a token, or when seekd runs with no check and the token is not valid.
  Caller CallerOf(const grpc::ServerContextBase& context);
  [[nodiscard]] Result<NewToken> Create(std::string_view name, Role role);
  [[nodiscard]] Result<storage::TokenRecord> Revoke(std::string_view reference);
  // Called after each revocation (the event log wakes its watchers, which then end if theirs
  // was the token). Set it before serving.
  void SetOnRevoke(std::function<void()> on_revoke) { on_revoke_ = std::move(on_revoke); }
  [[nodiscard]] Result<std::vector<storage::TokenRecord>> List();
  bool IsRevoked(const std::string& token_id) const;
  // Stores when tokens were last used; does so at most once a minute unless `now`.
  void FlushLastUsed(bool now = false);

 private:
  struct Entry {
    std::string name;
    Role role = Role::kViewer;
    std::string secret_sha256;
    bool revoked = false;
  };
  storage::Database& db_;
  std::optional<Role> anonymous_;
  mutable std::mutex mutex_;
  std::map<std::string, Entry> by_id_;
  std::set<std::string> used_;  // since the last flush
  std::function<void()> on_revoke_;
  std::chrono::steady_clock::time_point flushed_ = std::chrono::steady_clock::now();
};

// Failed authentications, counted over a minute: past `per_minute`, bad tokens are refused
// without being checked (RESOURCE_EXHAUSTED) and logged once a minute. gRPC's auth hook does not
// see the peer's address, so the count is the server's, not a peer's.
class FailureLimiter {
 public:
  explicit FailureLimiter(int per_minute) : per_minute_(per_minute) {}
  // Counts one failure; false when past the limit.
  bool Allow(std::string_view method, std::string_view why);
  bool Limited();

 private:
  std::mutex mutex_;
  int per_minute_;
  int count_ = 0;
  int suppressed_ = 0;
  std::chrono::steady_clock::time_point window_ = std::chrono::steady_clock::now();
};

// The check: runs in gRPC before the call reaches a handler. UNAUTHENTICATED for a missing,
// malformed, unknown or revoked token (a missing one is the anonymous role when `anonymous` is
// set), PERMISSION_DENIED for a role below the method's (for GetDetectionImage, `photo_role`:
// the photos may show people).
class AuthProcessor final : public grpc::AuthMetadataProcessor {
 public:
  AuthProcessor(TokenRegistry& tokens, std::optional<Role> anonymous, int failures_per_minute,
                Role photo_role = Role::kViewer)
      : tokens_(tokens),
        anonymous_(anonymous),
        limiter_(failures_per_minute),
        photo_role_(photo_role) {}
  bool IsBlocking() const override { return false; }
  grpc::Status Process(const InputMetadata& metadata, grpc::AuthContext* context,
                       OutputMetadata* consumed, OutputMetadata* response) override;

 private:
  Result<Caller> Identify(const InputMetadata& metadata, std::string_view method);
  TokenRegistry& tokens_;
  std::optional<Role> anonymous_;
  FailureLimiter limiter_;
  Role photo_role_;
};

// Logs every mutating call once it is answered: method, caller, role and outcome (one spdlog
// line each, "audit: ..."); stores the tokens' last use now and then.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeAuditFactory(
    TokenRegistry& tokens);

}  // namespace seekd::server
