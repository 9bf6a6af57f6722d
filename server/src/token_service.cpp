// TokenService: admin-only management of the access tokens (the role check runs before).
#include <google/protobuf/util/time_util.h>
#include <spdlog/spdlog.h>

#include "services.hpp"
#include "status_mapping.hpp"

namespace seekd::server {
namespace {

void SetTime(const std::string& text, google::protobuf::Timestamp* out) {
  google::protobuf::Timestamp ts;
  if (!text.empty() && google::protobuf::util::TimeUtil::FromString(text, &ts)) *out = ts;
}

void ToProto(const storage::TokenRecord& in, v1::Token* out) {
  out->set_id(in.id);
  out->set_name(in.name);
  out->set_role(
      static_cast<v1::Role>(static_cast<int>(ParseRole(in.role).value_or(Role::kViewer))));
  SetTime(in.created_at, out->mutable_create_time());
  if (!in.last_used_at.empty()) SetTime(in.last_used_at, out->mutable_last_use_time());
  if (!in.revoked_at.empty()) SetTime(in.revoked_at, out->mutable_revoke_time());
}

}  // namespace

grpc::Status TokenServiceImpl::CreateToken(grpc::ServerContext* context,
                                           const v1::CreateTokenRequest* request,
                                           v1::CreateTokenResponse* response) {
  if (request->role() == v1::ROLE_UNSPECIFIED || !v1::Role_IsValid(request->role())) {
    return ToGrpc(Status::InvalidArgument("role must be VIEWER, OPERATOR or ADMIN"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto made,
                              tokens_.Create(request->name(), static_cast<Role>(request->role())));
  SPDLOG_INFO("token {} ({}) created by {}", made.record.name, made.record.role,
              tokens_.CallerOf(*context).name);
  ToProto(made.record, response->mutable_token());
  response->set_secret(made.bearer);
  return grpc::Status::OK;
}

grpc::Status TokenServiceImpl::ListTokens(grpc::ServerContext*, const v1::ListTokensRequest*,
                                          v1::ListTokensResponse* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto all, tokens_.List());
  for (const auto& t : all) ToProto(t, response->add_tokens());
  return grpc::Status::OK;
}

grpc::Status TokenServiceImpl::RevokeToken(grpc::ServerContext* context,
                                           const v1::RevokeTokenRequest* request,
                                           v1::Token* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto revoked, tokens_.Revoke(request->token()));
  SPDLOG_INFO("token {} revoked by {}", revoked.name, tokens_.CallerOf(*context).name);
  ToProto(revoked, response);
  return grpc::Status::OK;
}

}  // namespace seekd::server
