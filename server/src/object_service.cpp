#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "convert.hpp"
#include "seekd/core/names.hpp"
#include "seekd/storage/image_repository.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/vision/categories.hpp"
#include "services.hpp"
#include "status_mapping.hpp"

namespace seekd::server {
namespace {

// A request's categories, checked (vision/categories.hpp).
Result<std::vector<std::string>> Categories(
    const google::protobuf::RepeatedPtrField<std::string>& words) {
  std::vector<std::string> out(words.begin(), words.end());
  SEEKD_RETURN_IF_ERROR(vision::ValidateCategories(out));
  return out;
}

}  // namespace

grpc::Status ObjectServiceImpl::CreateObject(grpc::ServerContext*,
                                             const v1::CreateObjectRequest* request,
                                             v1::Object* response) {
  SEEKD_GRPC_RETURN_IF_ERROR(ValidateObjectName(request->name()));
  if (storage::ParseId("obj", request->name())) {
    return ToGrpc(Status::InvalidArgument("object name '" + request->name() +
                                          "' looks like an object id; choose another"));
  }
  auto categories = Categories(request->categories());
  if (!categories.ok()) return ToGrpc(categories.status());
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto record,
                              storage::ObjectRepository(db_).Create(request->name(), *categories));
  SPDLOG_INFO("object created: id={} name='{}' categories='{}'", record.id, record.name,
              fmt::join(record.categories, ","));
  ToProto(record, response);
  return grpc::Status::OK;
}

grpc::Status ObjectServiceImpl::SetObjectCategories(grpc::ServerContext*,
                                                    const v1::SetObjectCategoriesRequest* request,
                                                    v1::Object* response) {
  if (request->object().empty()) {
    return ToGrpc(Status::InvalidArgument("object must name an object (id or name)"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto categories, Categories(request->categories()));
  SEEKD_GRPC_ASSIGN_OR_RETURN(
      auto record, storage::ObjectRepository(db_).SetCategories(request->object(), categories));
  SPDLOG_INFO("object {} '{}': categories '{}'", record.id, record.name,
              fmt::join(record.categories, ","));
  ToProto(record, response);
  return grpc::Status::OK;
}

grpc::Status ObjectServiceImpl::ListObjects(grpc::ServerContext*,
                                            const v1::ListObjectsRequest* request,
                                            v1::ListObjectsResponse* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto page,
                              PageFromProto(request->page_size(), request->page_token()));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto records, storage::ObjectRepository(db_).List(page));
  for (const auto& r : records.items) ToProto(r, response->add_objects());
  response->set_next_page_token(MakePageToken(records.next_after_row));
  return grpc::Status::OK;
}

grpc::Status ObjectServiceImpl::DeleteObject(grpc::ServerContext*,
                                             const v1::DeleteObjectRequest* request,
                                             v1::DeleteObjectResponse* response) {
  if (request->object().empty()) {
    return ToGrpc(Status::InvalidArgument("object must name an object (id or name)"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(
      auto deleted, storage::ObjectRepository(db_).Delete(request->object(), request->force()));
  SPDLOG_INFO("object deleted: '{}' with {} prior(s)", request->object(), deleted);
  response->set_deleted_priors(static_cast<std::uint32_t>(deleted));
  return grpc::Status::OK;
}

grpc::Status ObjectServiceImpl::SetPrior(grpc::ServerContext*, const v1::SetPriorRequest* request,
                                         v1::Prior* response) {
  if (request->location_id().empty() || request->object().empty()) {
    return ToGrpc(Status::InvalidArgument("SetPrior needs location_id and object"));
  }
  std::optional<PriorCategory> category;
  if (request->category() != v1::PRIOR_CATEGORY_UNSPECIFIED) {
    auto c = FromProto(request->category(), request->object());
    if (!c.ok()) return ToGrpc(c.status());
    category = *c;
  }
  auto record =
      storage::ObjectRepository(db_).SetPrior(request->location_id(), request->object(), category);
  if (!record.ok()) return ToGrpc(record.status());
  SPDLOG_INFO("prior {}: location={} object='{}' category={}", category ? "set" : "cleared",
              record->location_id, record->object,
              category ? ToString(*category) : std::string_view("none"));
  ToProto(*record, response);
  if (!category) response->set_category(v1::PRIOR_CATEGORY_UNSPECIFIED);
  return grpc::Status::OK;
}

grpc::Status ObjectServiceImpl::GetPriors(grpc::ServerContext*, const v1::GetPriorsRequest* request,
                                          v1::GetPriorsResponse* response) {
  auto read = db_.Read();  // one snapshot: the priors and what was learned of them
  auto records =
      storage::ObjectRepository(db_).GetPriors(request->location_id(), request->object());
  if (!records.ok()) return ToGrpc(records.status());
  for (const auto& r : *records) ToProto(r, response->add_priors());
  return ToGrpc(AddLearned(response));
}

}  // namespace seekd::server

namespace seekd::server {

namespace {

void ToProto(const storage::ObjectImageRecord& r, v1::ObjectImage* out) {
  out->set_id(r.id);
  out->set_object(r.object);
  out->set_media_type(r.media_type);
  out->set_width(r.width);
  out->set_height(r.height);
  out->set_bytes(r.bytes);
  out->set_created_at(r.created_at);
}

}  // namespace

grpc::Status ObjectServiceImpl::AddObjectImage(grpc::ServerContext*,
                                               const v1::AddObjectImageRequest* request,
                                               v1::ObjectImage* response) {
  if (request->object().empty()) {
    return ToGrpc(Status::InvalidArgument("object must name an object (id or name)"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto object, storage::ObjectRepository(db_).Get(request->object()));
  int features = 0;
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto record, models_.Add(object.name, request->data(), &features));
  SPDLOG_INFO("object {}: reference image {} added ({}x{}, {} bytes, {} features)", object.name,
              record.id, record.width, record.height, record.bytes, features);
  ToProto(record, response);
  response->set_features(features);
  return grpc::Status::OK;
}

grpc::Status ObjectServiceImpl::ListObjectImages(grpc::ServerContext*,
                                                 const v1::ListObjectImagesRequest* request,
                                                 v1::ListObjectImagesResponse* response) {
  if (request->object().empty()) {
    return ToGrpc(Status::InvalidArgument("object must name an object (id or name)"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto object, storage::ObjectRepository(db_).Get(request->object()));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto images,
                              storage::ImageRepository(db_).ListObjectImages(object.name));
  for (const auto& r : images) ToProto(r, response->add_images());
  return grpc::Status::OK;
}

grpc::Status ObjectServiceImpl::DeleteObjectImage(grpc::ServerContext*,
                                                  const v1::DeleteObjectImageRequest* request,
                                                  v1::DeleteObjectImageResponse*) {
  if (request->image_id().empty()) {
    return ToGrpc(Status::InvalidArgument("image_id must name a reference image, e.g. img-3"));
  }
  if (Status s = storage::ImageRepository(db_).DeleteObjectImage(request->image_id()); !s.ok()) {
    return ToGrpc(s);
  }
  SPDLOG_INFO("reference image {} deleted", request->image_id());
  return grpc::Status::OK;
}

}  // namespace seekd::server
