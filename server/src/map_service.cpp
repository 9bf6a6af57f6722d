#include <spdlog/spdlog.h>

#include "convert.hpp"
#include "seekd/core/names.hpp"
#include "seekd/maps/map_picture.hpp"
#include "seekd/storage/repositories.hpp"
#include "services.hpp"
#include "status_mapping.hpp"

namespace seekd::server {
namespace {

Status RequireReference(const std::string& value, std::string_view field) {
  if (value.empty())
    return Status::InvalidArgument(std::string(field) + " must name a map (id or name)");
  return Status::Ok();
}

// A map by id or name, with its image and YAML as imported.
Result<std::pair<storage::MapRecord, storage::MapSource>> StoredMap(storage::Database& db,
                                                                    const std::string& ref) {
  if (Status s = RequireReference(ref, "map"); !s.ok()) return s;
  storage::MapRepository repo(db);
  auto record = repo.Get(ref);
  if (!record.ok()) return record.status();
  auto source = repo.LoadSource(record->id);
  if (!source.ok()) return source.status();
  return std::make_pair(std::move(record).value(), std::move(source).value());
}

}  // namespace

grpc::Status MapServiceImpl::ImportMap(grpc::ServerContext*, const v1::ImportMapRequest* request,
                                       v1::Map* response) {
  SEEKD_GRPC_RETURN_IF_ERROR(ValidateDisplayName(request->name(), "map name"));
  if (storage::ParseId("map", request->name())) {
    return ToGrpc(Status::InvalidArgument("map name '" + request->name() +
                                          "' looks like a map id; choose another"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto yaml, maps::ParseMapYaml(request->yaml()));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto grid,
                              maps::DecodeMapImage(yaml, request->image_data(), limits_));

  storage::NewMap map{request->name(), request->yaml(), request->image_data(), yaml,
                      std::move(grid)};
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto record, storage::MapRepository(db_).Create(map));
  SPDLOG_INFO("map imported: id={} name='{}' {}x{} cells at {} m, {} free, {} occupied", record.id,
              record.name, record.info.width, record.info.height, record.info.resolution,
              record.counts.free, record.counts.occupied);
  ToProto(record, response);
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::GetMap(grpc::ServerContext*, const v1::GetMapRequest* request,
                                    v1::Map* response) {
  SEEKD_GRPC_RETURN_IF_ERROR(RequireReference(request->map(), "map"));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto record, storage::MapRepository(db_).Get(request->map()));
  ToProto(record, response);
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::ListMaps(grpc::ServerContext*, const v1::ListMapsRequest* request,
                                      v1::ListMapsResponse* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto page,
                              PageFromProto(request->page_size(), request->page_token()));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto records, storage::MapRepository(db_).List(page));
  for (const auto& r : records.items) ToProto(r, response->add_maps());
  response->set_next_page_token(MakePageToken(records.next_after_row));
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::DeleteMap(grpc::ServerContext*, const v1::DeleteMapRequest* request,
                                       v1::DeleteMapResponse* response) {
  SEEKD_GRPC_RETURN_IF_ERROR(RequireReference(request->map(), "map"));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto deleted,
                              storage::MapRepository(db_).Delete(request->map(), request->force()));
  SPDLOG_INFO("map deleted: '{}' with {} location(s)", request->map(), deleted);
  response->set_deleted_locations(static_cast<std::uint32_t>(deleted));
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::GetMapImage(grpc::ServerContext*,
                                         const v1::GetMapImageRequest* request,
                                         v1::MapImage* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto map, StoredMap(db_, request->map()));
  const auto& [record, source] = map;
  response->set_map_id(record.id);
  response->set_yaml(source.yaml_text);
  response->set_image_data(source.image);
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::RenderMap(grpc::ServerContext*, const v1::RenderMapRequest* request,
                                       v1::RenderedMap* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto map, StoredMap(db_, request->map()));
  const auto& [record, source] = map;
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto locations, storage::LocationRepository(db_).ListAll(record.id));
  auto picture = maps::MapPicture::FromImage(source.image, record.info);
  if (!picture.ok())
    return ToGrpc(Status::Internal("map " + record.id + ": " + picture.status().message()));
  std::vector<maps::NamedPolygon> furniture;
  for (const auto& l : locations) furniture.push_back({l.spec.name, l.spec.polygon});
  picture->DrawFurniture(furniture);
  picture->DrawNames(furniture);
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto png, picture->Png());
  response->set_map_id(record.id);
  response->set_media_type("image/png");
  response->set_data(std::move(png));
  response->set_scale(picture->scale());
  return grpc::Status::OK;
}

}  // namespace seekd::server
