#pragma once
// Rules for user-chosen names, shared by the API, storage and file imports.

#include <cctype>
#include <string>
#include <string_view>

#include "seekd/core/status.hpp"

namespace seekd {

inline constexpr size_t kMaxNameLength = 64;

// Map and location names: 1-64 characters of letters, digits, space, '_', '-', '.', '\'', '(',
// ')', not starting or ending with a space. `what` names the thing in the message ("map name").
[[nodiscard]] inline Status ValidateDisplayName(std::string_view name, std::string_view what) {
  if (name.empty()) return Status::InvalidArgument(std::string(what) + " must not be empty");
  if (name.size() > kMaxNameLength) {
    return Status::InvalidArgument(std::string(what) + " is longer than 64 characters");
  }
  if (name.front() == ' ' || name.back() == ' ') {
    return Status::InvalidArgument(std::string(what) + " '" + std::string(name) +
                                   "' starts or ends with a space");
  }
  for (char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (!(std::isalnum(c) || c == ' ' || c == '_' || c == '-' || c == '.' || c == '\'' ||
          c == '(' || c == ')')) {
      return Status::InvalidArgument(std::string(what) + " '" + std::string(name) +
                                     "' may hold only letters, digits, space and _-.'()");
    }
  }
  return Status::Ok();
}

// Object names: 1-64 characters of lower-case letters, digits, space, '_', '-'.
[[nodiscard]] inline Status ValidateObjectName(std::string_view name) {
  if (name.empty()) return Status::InvalidArgument("object name must not be empty");
  if (name.size() > kMaxNameLength) {
    return Status::InvalidArgument("object name is longer than 64 characters");
  }
  if (name.front() == ' ' || name.back() == ' ') {
    return Status::InvalidArgument("object name '" + std::string(name) +
                                   "' starts or ends with a space");
  }
  for (char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (!(std::islower(c) || std::isdigit(c) || c == ' ' || c == '_' || c == '-')) {
      return Status::InvalidArgument("object name '" + std::string(name) +
                                     "' may hold only lower-case letters, digits, space, _ and -");
    }
  }
  return Status::Ok();
}

}  // namespace seekd
