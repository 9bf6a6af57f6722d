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
  if (Status s = ValidateDisplayName(request->name(), "map name"); !s.ok()) return ToGrpc(s);
  if (storage::ParseId("map", request->name())) {
    return ToGrpc(Status::InvalidArgument("map name '" + request->name() +
                                          "' looks like a map id; choose another"));
  }
  auto yaml = maps::ParseMapYaml(request->yaml());
  if (!yaml.ok()) return ToGrpc(yaml.status());
  auto grid = maps::DecodeMapImage(*yaml, request->image_data(), limits_);
  if (!grid.ok()) return ToGrpc(grid.status());

  storage::NewMap map{request->name(), request->yaml(), request->image_data(), *yaml,
                      std::move(grid).value()};
  auto record = storage::MapRepository(db_).Create(map);
  if (!record.ok()) return ToGrpc(record.status());
  spdlog::info("map imported: id={} name='{}' {}x{} cells at {} m, {} free, {} occupied",
               record->id, record->name, record->info.width, record->info.height,
               record->info.resolution, record->counts.free, record->counts.occupied);
  ToProto(*record, response);
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::GetMap(grpc::ServerContext*, const v1::GetMapRequest* request,
                                    v1::Map* response) {
  if (Status s = RequireReference(request->map(), "map"); !s.ok()) return ToGrpc(s);
  auto record = storage::MapRepository(db_).Get(request->map());
  if (!record.ok()) return ToGrpc(record.status());
  ToProto(*record, response);
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::ListMaps(grpc::ServerContext*, const v1::ListMapsRequest* request,
                                      v1::ListMapsResponse* response) {
  auto page = PageFromProto(request->page_size(), request->page_token());
  if (!page.ok()) return ToGrpc(page.status());
  auto records = storage::MapRepository(db_).List(*page);
  if (!records.ok()) return ToGrpc(records.status());
  for (const auto& r : records->items) ToProto(r, response->add_maps());
  response->set_next_page_token(MakePageToken(records->next_after_row));
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::DeleteMap(grpc::ServerContext*, const v1::DeleteMapRequest* request,
                                       v1::DeleteMapResponse* response) {
  if (Status s = RequireReference(request->map(), "map"); !s.ok()) return ToGrpc(s);
  auto deleted = storage::MapRepository(db_).Delete(request->map(), request->force());
  if (!deleted.ok()) return ToGrpc(deleted.status());
  spdlog::info("map deleted: '{}' with {} location(s)", request->map(), *deleted);
  response->set_deleted_locations(static_cast<std::uint32_t>(*deleted));
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::GetMapImage(grpc::ServerContext*,
                                         const v1::GetMapImageRequest* request,
                                         v1::MapImage* response) {
  auto map = StoredMap(db_, request->map());
  if (!map.ok()) return ToGrpc(map.status());
  const auto& [record, source] = *map;
  response->set_map_id(record.id);
  response->set_yaml(source.yaml_text);
  response->set_image_data(source.image);
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::RenderMap(grpc::ServerContext*, const v1::RenderMapRequest* request,
                                       v1::RenderedMap* response) {
  auto map = StoredMap(db_, request->map());
  if (!map.ok()) return ToGrpc(map.status());
  const auto& [record, source] = *map;
  auto locations = storage::LocationRepository(db_).ListAll(record.id);
  if (!locations.ok()) return ToGrpc(locations.status());
  auto picture = maps::MapPicture::FromImage(source.image, record.info);
  if (!picture.ok())
    return ToGrpc(Status::Internal("map " + record.id + ": " + picture.status().message()));
  std::vector<maps::NamedPolygon> furniture;
  for (const auto& l : *locations) furniture.push_back({l.spec.name, l.spec.polygon});
  picture->DrawFurniture(furniture);
  picture->DrawNames(furniture);
  auto png = picture->Png();
  if (!png.ok()) return ToGrpc(png.status());
  response->set_map_id(record.id);
  response->set_media_type("image/png");
  response->set_data(std::move(png).value());
  response->set_scale(picture->scale());
  return grpc::Status::OK;
}

}  // namespace seekd::server
