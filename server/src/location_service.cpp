#include <spdlog/spdlog.h>

#include "convert.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/vision/categories.hpp"
#include "services.hpp"
#include "status_mapping.hpp"

namespace seekd::server {
namespace {

// Validates a spec against its map's grid.
Status ValidateOnMap(storage::Database& db, std::string_view map_id,
                     const maps::LocationSpec& spec) {
  auto map = storage::MapRepository(db).Get(map_id);
  if (!map.ok()) return map.status();
  return maps::ValidateLocationSpec(spec, &map->info);
}

// True once the client cancelled the call or its deadline passed.
bool CallIsOver(const grpc::ServerContext& context) {
  return context.IsCancelled() || context.deadline() < std::chrono::system_clock::now();
}

}  // namespace

grpc::Status LocationServiceImpl::CreateLocation(grpc::ServerContext*,
                                                 const v1::CreateLocationRequest* request,
                                                 v1::Location* response) {
  const auto& in = request->location();
  if (in.map_id().empty()) {
    return ToGrpc(Status::InvalidArgument("location.map_id must name a map (id or name)"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto spec, FromProto(in));
  maps::NormaliseLevels(spec);
  SEEKD_GRPC_RETURN_IF_ERROR(ValidateOnMap(db_, in.map_id(), spec));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto record,
                              storage::LocationRepository(db_).Create(in.map_id(), spec));
  SPDLOG_INFO("location created: id={} map={} name='{}' {} vertices", record.id, record.map_id,
              record.spec.name, record.spec.polygon.size());
  ToProto(record, response);
  return grpc::Status::OK;
}

grpc::Status LocationServiceImpl::GetLocation(grpc::ServerContext*,
                                              const v1::GetLocationRequest* request,
                                              v1::Location* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto record, storage::LocationRepository(db_).Get(request->id()));
  ToProto(record, response);
  return grpc::Status::OK;
}

grpc::Status LocationServiceImpl::ListLocations(grpc::ServerContext*,
                                                const v1::ListLocationsRequest* request,
                                                v1::ListLocationsResponse* response) {
  if (request->map().empty()) {
    return ToGrpc(Status::InvalidArgument("map must name a map (id or name)"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto page,
                              PageFromProto(request->page_size(), request->page_token()));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto records,
                              storage::LocationRepository(db_).List(request->map(), page));
  for (const auto& r : records.items) ToProto(r, response->add_locations());
  response->set_next_page_token(MakePageToken(records.next_after_row));
  return grpc::Status::OK;
}

grpc::Status LocationServiceImpl::UpdateLocation(grpc::ServerContext*,
                                                 const v1::UpdateLocationRequest* request,
                                                 v1::Location* response) {
  storage::LocationRepository repo(db_);
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto current, repo.Get(request->location().id()));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto patch, FromProto(request->location()));

  maps::LocationSpec spec = current.spec;
  const auto& paths = request->update_mask().paths();
  const bool all = paths.empty();
  for (const auto& path : paths) {
    if (path != "name" && path != "polygon" && path != "height_m" && path != "priors" &&
        path != "levels") {
      return ToGrpc(Status::InvalidArgument(
          "update_mask path '" + path + "' is not one of name, polygon, height_m, priors, levels"));
    }
  }
  auto has = [&](std::string_view p) {
    return all || std::find(paths.begin(), paths.end(), p) != paths.end();
  };
  if (has("name")) spec.name = patch.name;
  if (has("polygon")) spec.polygon = patch.polygon;
  if (has("height_m")) spec.height_m = patch.height_m;
  if (has("priors")) spec.priors = patch.priors;
  if (has("levels")) spec.levels = patch.levels;
  maps::NormaliseLevels(spec);

  SEEKD_GRPC_RETURN_IF_ERROR(ValidateOnMap(db_, current.map_id, spec));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto record, repo.Update(current.id, spec));
  SPDLOG_INFO("location updated: id={} name='{}'", record.id, record.spec.name);
  ToProto(record, response);
  return grpc::Status::OK;
}

grpc::Status LocationServiceImpl::DeleteLocation(grpc::ServerContext*,
                                                 const v1::DeleteLocationRequest* request,
                                                 v1::DeleteLocationResponse*) {
  SEEKD_GRPC_RETURN_IF_ERROR(storage::LocationRepository(db_).Delete(request->id()));
  SPDLOG_INFO("location deleted: id={}", request->id());
  return grpc::Status::OK;
}

namespace {

// The objects' categories an imported document names, the words checked.
Result<maps::ObjectCategories> ImportedCategories(std::string_view geojson) {
  auto categories = maps::ParseObjectCategories(geojson);
  if (!categories.ok()) return categories.status();
  for (const auto& [object, words] : *categories) {
    SEEKD_RETURN_IF_ERROR(vision::ValidateCategories(words).WithPrefix("objects." + object));
  }
  return categories;
}

}  // namespace

// The categories of the objects the specs' priors name, for those that have some.
Result<maps::ObjectCategories> LocationServiceImpl::CategoriesOfPriors(
    const std::vector<maps::LocationSpec>& specs) {
  maps::ObjectCategories out;
  for (const auto& spec : specs) {
    for (const auto& [object, category] : spec.priors) {
      if (out.count(object)) continue;
      auto record = storage::ObjectRepository(db_).Get(object);
      if (!record.ok()) return record.status();
      if (!record->categories.empty()) out[object] = record->categories;
    }
  }
  return out;
}

grpc::Status LocationServiceImpl::ImportLocations(grpc::ServerContext* context,
                                                  const v1::ImportLocationsRequest* request,
                                                  v1::ImportLocationsResponse* response) {
  if (request->map().empty()) {
    return ToGrpc(Status::InvalidArgument("map must name a map (id or name)"));
  }
  auto map = storage::MapRepository(db_).Get(request->map());
  if (!map.ok()) return ToGrpc(map.status());
  auto specs = maps::ParseLocationsGeoJson(request->geojson(), &map->info,
                                           [context] { return CallIsOver(*context); });
  if (!specs.ok()) return ToGrpc(specs.status());
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto categories, ImportedCategories(request->geojson()));
  if (CallIsOver(*context)) {  // the client has gone: store nothing it will not hear about
    return ToGrpc(Status(StatusCode::kCancelled, "import cancelled; nothing was stored"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto result,
                              storage::LocationRepository(db_).Import(
                                  map->id, *specs, request->replace_existing(), categories));
  SPDLOG_INFO("locations imported: map={} count={} new objects={}", map->id,
              result.locations.size(), result.created_objects.size());
  for (const auto& r : result.locations) ToProto(r, response->add_locations());
  for (const auto& o : result.created_objects) response->add_created_objects(o);
  return grpc::Status::OK;
}

grpc::Status LocationServiceImpl::ExportLocations(grpc::ServerContext*,
                                                  const v1::ExportLocationsRequest* request,
                                                  v1::ExportLocationsResponse* response) {
  if (request->map().empty()) {
    return ToGrpc(Status::InvalidArgument("map must name a map (id or name)"));
  }
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto map, storage::MapRepository(db_).Get(request->map()));
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto records, storage::LocationRepository(db_).ListAll(map.id));
  std::vector<maps::LocationSpec> specs;
  for (const auto& r : records) specs.push_back(r.spec);
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto categories, CategoriesOfPriors(specs));
  response->set_geojson(maps::WriteLocationsGeoJson(map.name, specs, categories));
  return grpc::Status::OK;
}

}  // namespace seekd::server
