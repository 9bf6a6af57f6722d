#include "seekd/hw/remote_config.hpp"

#include <fstream>
#include <sstream>

#include "seekd/hw/config_values.hpp"

namespace seekd::hw {
namespace {

Result<std::string> ReadPem(const YAML::Node& v, const std::string& field) {
  const std::string path = v.as<std::string>();
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InvalidArgument(field + ": cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Status ParseRemoteKey(const std::string& key, const YAML::Node& v, const std::string& field,
                      RemoteOptions& o, bool& known) {
  known = true;
  std::string* pem = key == "tls_ca"     ? &o.tls_ca_pem
                     : key == "tls_cert" ? &o.tls_cert_pem
                     : key == "tls_key"  ? &o.tls_key_pem
                                         : nullptr;
  if (key == "address") {
    o.address = v.as<std::string>();
    if (o.address.empty()) return Status::InvalidArgument(field + " must be host:port");
  } else if (pem) {
    SEEKD_ASSIGN_OR_RETURN(auto text, ReadPem(v, field));
    *pem = std::move(text);
  } else if (key == "tls_server_name") {
    o.tls_server_name = v.as<std::string>();
  } else if (key == "lease_s") {
    return SetConfigNumber(o.lease_s, v, field, 0.1, 1);
  } else if (key == "connect_timeout_s") {
    return SetConfigNumber(o.connect_timeout_s, v, field, 0.1, 60);
  } else if (key == "reconnect_wait_s") {
    return SetConfigNumber(o.reconnect_wait_s, v, field, 0, 3600);
  } else if (key == "backoff_max_s") {
    return SetConfigNumber(o.backoff_max_s, v, field, 0.1, 300);
  } else {
    known = false;
  }
  return Status::Ok();
}

Status CheckRemoteOptions(const RemoteOptions& options) {
  if (options.address.empty())
    return Status::InvalidArgument("adapter remote needs an address (host:port)");
  return Status::Ok();
}

}  // namespace seekd::hw
