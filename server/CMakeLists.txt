add_library(seekd_server
  src/server.cpp
  src/instance_lock.cpp
  src/config.cpp
  src/status_mapping.cpp
  src/status_guard.cpp
  src/to_proto.cpp
  src/from_proto.cpp
  src/map_service.cpp
  src/location_service.cpp
  src/object_service.cpp
  src/search_service.cpp
  src/planning.cpp
  src/robots.cpp
  src/executor.cpp
  src/search_run.cpp
  src/auth.cpp
  src/token_service.cpp
)
target_include_directories(seekd_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_server
  PUBLIC seekd_core seekd_maps seekd_planner seekd_hw seekd_hw_remote seekd_storage seekd_proto yaml-cpp
  PRIVATE seekd_warnings gRPC::grpc++ gRPC::grpc++_reflection spdlog::spdlog nlohmann_json::nlohmann_json
    OpenSSL::Crypto)

add_executable(seekd src/main.cpp)
target_link_libraries(seekd PRIVATE seekd_server seekd_warnings spdlog::spdlog CLI11::CLI11)
