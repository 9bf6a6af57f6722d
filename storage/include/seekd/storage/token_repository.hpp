#pragma once
// Access tokens as stored: a name, a role and the SHA-256 of the secret (never the secret).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/storage/database.hpp"

namespace seekd::storage {

struct TokenRecord {
  std::string id;  // "tok-N": the public part of the token
  std::string name;
  std::string role;           // viewer, operator or admin
  std::string secret_sha256;  // 32 bytes
  std::string created_at;
  std::string last_used_at;  // empty when never used
  std::string revoked_at;    // empty while valid
};

class TokenRepository {
 public:
  explicit TokenRepository(Database& db) : db_(db) {}
  // ALREADY_EXISTS for a name in use (revoked tokens keep their names).
  [[nodiscard]] Result<TokenRecord> Create(std::string_view name, std::string_view role,
                                           std::string_view secret_sha256);
  [[nodiscard]] Result<std::vector<TokenRecord>> List();
  // By id or name. NOT_FOUND for neither; revoking a revoked token changes nothing.
  [[nodiscard]] Result<TokenRecord> Revoke(std::string_view reference);
  // Records when the tokens were last used (the time is the database's now).
  [[nodiscard]] Status Touch(const std::vector<std::string>& ids);

 private:
  Database& db_;
};

}  // namespace seekd::storage
