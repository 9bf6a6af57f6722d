# seekd-export: every search's events from a seekd into PostgreSQL (docs/operations.md). Built
# where libpqxx is installed (scripts/deps/build.txt lists it).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PQXX IMPORTED_TARGET libpqxx)
if(NOT PQXX_FOUND)
  message(STATUS "libpqxx not found: seekd-export is not built (apt install libpqxx-dev)")
  return()
endif()

add_library(seekd_exporter src/rows.cpp src/postgres.cpp src/exporter.cpp)
target_include_directories(seekd_exporter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(seekd_exporter
  PUBLIC seekd_proto gRPC::grpc++ PkgConfig::PQXX
  PRIVATE seekd_warnings spdlog::spdlog nlohmann_json::nlohmann_json)

add_executable(seekd-export src/main.cpp)
target_link_libraries(seekd-export PRIVATE seekd_exporter seekd_client_access seekd_log
  seekd_warnings spdlog::spdlog CLI11::CLI11)
