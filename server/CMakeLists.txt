find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

# The caregiver web app (web/), compiled into seekd: the binary serves it with nothing beside it.
set(SEEKD_WEB_FILES index.html style.css app.js api.js map.js words.js)
list(TRANSFORM SEEKD_WEB_FILES PREPEND ${CMAKE_SOURCE_DIR}/web/ OUTPUT_VARIABLE _web_paths)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
    -DROOT=${CMAKE_SOURCE_DIR}/web "-DFILES=${SEEKD_WEB_FILES}"
    -P ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${_web_paths} ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the web app"
  VERBATIM)

# The gRPC settings seekd serves with, shared with the load study's baseline server.
add_library(seekd_grpc_settings src/grpc_settings.cpp)
target_include_directories(seekd_grpc_settings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_grpc_settings
  PUBLIC gRPC::grpc++
  PRIVATE seekd_proto seekd_warnings gRPC::grpc++_reflection absl::synchronization)

add_library(seekd_server
  src/server.cpp
  src/photo_retention.cpp
  src/instance_lock.cpp
  src/config.cpp
  src/status_mapping.cpp
  src/status_guard.cpp
  src/metrics.cpp
  src/to_proto.cpp
  src/from_proto.cpp
  src/map_service.cpp
  src/location_service.cpp
  src/object_service.cpp
  src/object_memory.cpp
  src/search_service.cpp
  src/robot_service.cpp
  src/planning.cpp
  src/learned.cpp
  src/remote_kind.cpp
  src/robot_kinds.cpp
  src/robots.cpp
  src/sim_kind.cpp
  src/executor.cpp
  src/event_log.cpp
  src/stored_event.cpp
  src/log_sink.cpp
  src/watch_stream.cpp
  src/auth.cpp
  src/token_service.cpp
  src/object_models.cpp
  src/http_gateway.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
)
# seekd_build_info's version label.
set_source_files_properties(src/metrics.cpp PROPERTIES
  COMPILE_DEFINITIONS SEEKD_VERSION="${PROJECT_VERSION}")
target_include_directories(seekd_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(seekd_server
  PUBLIC seekd_core seekd_log seekd_maps seekd_planner seekd_search seekd_hw seekd_hw_remote seekd_hw_vision seekd_sim seekd_storage seekd_proto yaml-cpp
    seekd_grpc_settings
  PRIVATE seekd_warnings gRPC::grpc++ gRPC::grpc++_reflection spdlog::spdlog nlohmann_json::nlohmann_json
    OpenSSL::Crypto PkgConfig::HTTPLIB)

add_executable(seekd src/main.cpp)
target_link_libraries(seekd PRIVATE seekd_server seekd_vision seekd_warnings spdlog::spdlog CLI11::CLI11)
