#pragma once
// The gRPC services over storage. Each handler validates its request fully before it writes.

#include "seekd/maps/occupancy_grid.hpp"
#include "seekd/server/auth.hpp"
#include "seekd/server/executor.hpp"
#include "seekd/server/metrics.hpp"
#include "seekd/server/object_models.hpp"
#include "seekd/server/planning.hpp"
#include "seekd/server/robots.hpp"
#include "seekd/storage/database.hpp"
#include "seekd/v1/locations.grpc.pb.h"
#include "seekd/v1/maps.grpc.pb.h"
#include "seekd/v1/objects.grpc.pb.h"
#include "seekd/v1/operations.grpc.pb.h"
#include "seekd/v1/robots.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"
#include "seekd/v1/tokens.grpc.pb.h"
#include "watch_stream.hpp"

namespace seekd::server {

class MapServiceImpl final : public v1::MapService::Service {
 public:
  MapServiceImpl(storage::Database& db, maps::ImportLimits limits) : db_(db), limits_(limits) {}

  grpc::Status ImportMap(grpc::ServerContext*, const v1::ImportMapRequest*, v1::Map*) override;
  grpc::Status GetMap(grpc::ServerContext*, const v1::GetMapRequest*, v1::Map*) override;
  grpc::Status ListMaps(grpc::ServerContext*, const v1::ListMapsRequest*,
                        v1::ListMapsResponse*) override;
  grpc::Status DeleteMap(grpc::ServerContext*, const v1::DeleteMapRequest*,
                         v1::DeleteMapResponse*) override;
  grpc::Status GetMapImage(grpc::ServerContext*, const v1::GetMapImageRequest*,
                           v1::MapImage*) override;
  grpc::Status RenderMap(grpc::ServerContext*, const v1::RenderMapRequest*,
                         v1::RenderedMap*) override;

 private:
  storage::Database& db_;
  maps::ImportLimits limits_;
};

class LocationServiceImpl final : public v1::LocationService::Service {
 public:
  explicit LocationServiceImpl(storage::Database& db) : db_(db) {}

  grpc::Status CreateLocation(grpc::ServerContext*, const v1::CreateLocationRequest*,
                              v1::Location*) override;
  grpc::Status GetLocation(grpc::ServerContext*, const v1::GetLocationRequest*,
                           v1::Location*) override;
  grpc::Status ListLocations(grpc::ServerContext*, const v1::ListLocationsRequest*,
                             v1::ListLocationsResponse*) override;
  grpc::Status UpdateLocation(grpc::ServerContext*, const v1::UpdateLocationRequest*,
                              v1::Location*) override;
  grpc::Status DeleteLocation(grpc::ServerContext*, const v1::DeleteLocationRequest*,
                              v1::DeleteLocationResponse*) override;
  grpc::Status ImportLocations(grpc::ServerContext*, const v1::ImportLocationsRequest*,
                               v1::ImportLocationsResponse*) override;
  grpc::Status ExportLocations(grpc::ServerContext*, const v1::ExportLocationsRequest*,
                               v1::ExportLocationsResponse*) override;

 private:
  Result<maps::ObjectCategories> CategoriesOfPriors(const std::vector<maps::LocationSpec>& specs);

  storage::Database& db_;
};

class ObjectServiceImpl final : public v1::ObjectService::Service {
 public:
  // `calendar`: Unix seconds, for the age of the memory of searches.
  ObjectServiceImpl(storage::Database& db, ObjectModels& models, const Clock& calendar)
      : db_(db), models_(models), calendar_(calendar) {}

  grpc::Status CreateObject(grpc::ServerContext*, const v1::CreateObjectRequest*,
                            v1::Object*) override;
  grpc::Status SetObjectCategories(grpc::ServerContext*, const v1::SetObjectCategoriesRequest*,
                                   v1::Object*) override;
  grpc::Status ListObjects(grpc::ServerContext*, const v1::ListObjectsRequest*,
                           v1::ListObjectsResponse*) override;
  grpc::Status DeleteObject(grpc::ServerContext*, const v1::DeleteObjectRequest*,
                            v1::DeleteObjectResponse*) override;
  grpc::Status SetPrior(grpc::ServerContext*, const v1::SetPriorRequest*, v1::Prior*) override;
  grpc::Status GetPriors(grpc::ServerContext*, const v1::GetPriorsRequest*,
                         v1::GetPriorsResponse*) override;
  grpc::Status WhereIs(grpc::ServerContext*, const v1::WhereIsRequest*,
                       v1::WhereIsResponse*) override;
  grpc::Status AddObjectImage(grpc::ServerContext*, const v1::AddObjectImageRequest*,
                              v1::ObjectImage*) override;
  grpc::Status ListObjectImages(grpc::ServerContext*, const v1::ListObjectImagesRequest*,
                                v1::ListObjectImagesResponse*) override;
  grpc::Status DeleteObjectImage(grpc::ServerContext*, const v1::DeleteObjectImageRequest*,
                                 v1::DeleteObjectImageResponse*) override;

 private:
  Status AddLearned(v1::GetPriorsResponse* response);

  storage::Database& db_;
  ObjectModels& models_;
  const Clock& calendar_;
};

// WatchSearch is asynchronous (WatchStreams serves it: no thread per stream); the rest are
// synchronous.
class SearchServiceImpl final : public WatchService {
 public:
  SearchServiceImpl(storage::Database& db, CostmapCache& costmaps, SearchExecutor& executor,
                    EventLog& log, TokenRegistry& tokens)
      : db_(db), costmaps_(costmaps), executor_(executor), log_(log), tokens_(tokens) {}

  grpc::Status PlanSearch(grpc::ServerContext*, const v1::PlanSearchRequest*,
                          v1::SearchPlan*) override;
  grpc::Status StartSearch(grpc::ServerContext*, const v1::StartSearchRequest*,
                           v1::Search*) override;
  grpc::Status GetSearch(grpc::ServerContext*, const v1::GetSearchRequest*, v1::Search*) override;
  grpc::Status ListSearches(grpc::ServerContext*, const v1::ListSearchesRequest*,
                            v1::ListSearchesResponse*) override;
  grpc::Status CancelSearch(grpc::ServerContext*, const v1::CancelSearchRequest*,
                            v1::Search*) override;
  grpc::Status GetDetectionImage(grpc::ServerContext*, const v1::GetDetectionImageRequest*,
                                 v1::DetectionImage*) override;

 private:
  grpc::Status PlanForSeveral(const v1::PlanSearchRequest& request, const PlanRequest& plan_request,
                              v1::SearchPlan* response);
  Status TeamOf(const v1::PlanSearchRequest& request, const PlanRequest& plan_request,
                std::vector<Eigen::Vector2d>& starts, std::vector<search::RobotPace>& paces);

  storage::Database& db_;
  CostmapCache& costmaps_;
  SearchExecutor& executor_;
  EventLog& log_;
  TokenRegistry& tokens_;
};

class RobotServiceImpl final : public v1::RobotService::Service {
 public:
  explicit RobotServiceImpl(RobotRegistry& robots) : robots_(robots) {}
  grpc::Status ListRobots(grpc::ServerContext*, const v1::ListRobotsRequest*,
                          v1::ListRobotsResponse*) override;
  grpc::Status GetRobot(grpc::ServerContext*, const v1::GetRobotRequest*, v1::Robot*) override;

 private:
  RobotRegistry& robots_;
};

class TokenServiceImpl final : public v1::TokenService::Service {
 public:
  explicit TokenServiceImpl(TokenRegistry& tokens) : tokens_(tokens) {}
  grpc::Status CreateToken(grpc::ServerContext*, const v1::CreateTokenRequest*,
                           v1::CreateTokenResponse*) override;
  grpc::Status ListTokens(grpc::ServerContext*, const v1::ListTokensRequest*,
                          v1::ListTokensResponse*) override;
  grpc::Status RevokeToken(grpc::ServerContext*, const v1::RevokeTokenRequest*,
                           v1::Token*) override;

 private:
  TokenRegistry& tokens_;
};

class OperationsServiceImpl final : public v1::OperationsService::Service {
 public:
  explicit OperationsServiceImpl(const Metrics& metrics) : metrics_(metrics) {}
  grpc::Status GetMetrics(grpc::ServerContext*, const v1::GetMetricsRequest*,
                          v1::MetricsText* out) override {
    out->set_text(metrics_.Text());
    return grpc::Status::OK;
  }

 private:
  const Metrics& metrics_;
};

}  // namespace seekd::server
