#pragma once
// Addresses as seekd and seekctl spell them: "host:port", "[v6]:port" or "unix:path".

#include <string_view>

namespace seekd {

// True for 127.0.0.0/8, ::1, localhost and unix: addresses: connections that cannot come from
// another machine.
inline bool IsLoopbackAddress(std::string_view address) {
  if (address.rfind("unix:", 0) == 0) return true;
  const auto colon = address.rfind(':');
  std::string_view host =
      address.substr(0, colon == std::string_view::npos ? address.size() : colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

}  // namespace seekd
