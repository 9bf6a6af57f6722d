find_package(benchmark REQUIRED)
add_executable(planner_bench planner_bench.cpp)
target_compile_definitions(planner_bench PRIVATE SEEKD_DATA_DIR="${SEEKD_DATA_DIR}")
target_link_libraries(planner_bench PRIVATE seekd_server seekd_planner seekd_storage seekd_maps
  seekd_warnings benchmark::benchmark)

add_executable(expected_time_bench expected_time_bench.cpp)
target_link_libraries(expected_time_bench PRIVATE seekd_planner seekd_warnings benchmark::benchmark)

add_executable(team_bench team_bench.cpp)
target_include_directories(team_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/planner)
target_link_libraries(team_bench PRIVATE seekd_planner seekd_warnings benchmark::benchmark)

add_executable(access_bench access_bench.cpp)
target_compile_definitions(access_bench PRIVATE SEEKD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(access_bench PRIVATE seekd_server seekd_storage seekd_warnings
  gRPC::grpc++ benchmark::benchmark)

add_executable(driver_bench driver_bench.cpp)
target_compile_definitions(driver_bench PRIVATE SEEKD_DATA_DIR="${SEEKD_DATA_DIR}")
target_link_libraries(driver_bench PRIVATE seekd_server seekd_driver seekd_sim_world seekd_hw_remote seekd_mock
  seekd_warnings gRPC::grpc++ benchmark::benchmark)

add_executable(vision_bench vision_bench.cpp)
target_compile_definitions(vision_bench PRIVATE SEEKD_DATA_DIR="${SEEKD_DATA_DIR}"
  SEEKD_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
target_link_libraries(vision_bench PRIVATE seekd_vision seekd_warnings OpenCV::imgcodecs
  benchmark::benchmark)

# The load generator and its baseline server (docs/performance.md, scripts/load-study.sh).
add_executable(seekd-loadgen load/loadgen.cpp load/load_common.cpp load/load_streams.cpp)
target_link_libraries(seekd-loadgen PRIVATE seekd_proto seekd_core seekd_warnings gRPC::grpc++
  CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(seekd-baseline-server load/baseline_server.cpp)
target_link_libraries(seekd-baseline-server PRIVATE seekd_proto seekd_grpc_settings seekd_vision
  seekd_warnings gRPC::grpc++ protobuf::libprotobuf CLI11::CLI11)

add_executable(event_log_bench event_log_bench.cpp)
target_include_directories(event_log_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(event_log_bench PRIVATE SEEKD_DATA_DIR="${SEEKD_DATA_DIR}"
  SEEKD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(event_log_bench PRIVATE seekd_server seekd_storage seekd_vision seekd_warnings
  benchmark::benchmark)

add_executable(metrics_bench metrics_bench.cpp)
target_link_libraries(metrics_bench PRIVATE seekd_server seekd_warnings benchmark::benchmark)
