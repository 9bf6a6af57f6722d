// RobotService: the robots this seekd drives, their state and pose.
#include "convert.hpp"
#include "services.hpp"
#include "status_mapping.hpp"

namespace seekd::server {

grpc::Status RobotServiceImpl::ListRobots(grpc::ServerContext*, const v1::ListRobotsRequest*,
                                          v1::ListRobotsResponse* response) {
  for (const auto& r : robots_.List()) ToProto(r, response->add_robots());
  return grpc::Status::OK;
}

grpc::Status RobotServiceImpl::GetRobot(grpc::ServerContext*, const v1::GetRobotRequest* request,
                                        v1::Robot* response) {
  SEEKD_GRPC_ASSIGN_OR_RETURN(auto robot, robots_.Get(request->id()));
  ToProto(robot, response);
  return grpc::Status::OK;
}

}  // namespace seekd::server
