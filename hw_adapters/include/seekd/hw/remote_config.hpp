#pragma once
// The reader of an `adapter: remote` entry's own keys (seekd.yaml's `robots:`).

#include <yaml-cpp/yaml.h>

#include <string>

#include "seekd/hw/remote.hpp"

namespace seekd::hw {

// One key of the entry into `options`: address, tls_ca, tls_cert, tls_key (PEM files, read
// now), tls_server_name, lease_s, connect_timeout_s, reconnect_wait_s, backoff_max_s. `known`
// is false for a key remote does not take. INVALID_ARGUMENT naming `field` for a bad value or a
// file that cannot be read.
[[nodiscard]] Status ParseRemoteKey(const std::string& key, const YAML::Node& value,
                                    const std::string& field, RemoteOptions& options, bool& known);

// INVALID_ARGUMENT without an address.
[[nodiscard]] Status CheckRemoteOptions(const RemoteOptions& options);

}  // namespace seekd::hw
