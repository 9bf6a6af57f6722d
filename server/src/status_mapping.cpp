#include "status_mapping.hpp"

namespace seekd::server {

grpc::Status ToGrpc(const Status& status) {
  if (status.ok()) return grpc::Status::OK;
  // google.rpc.Code and grpc::StatusCode share their numbers.
  return {static_cast<grpc::StatusCode>(static_cast<int>(status.code())), status.message()};
}

}  // namespace seekd::server
