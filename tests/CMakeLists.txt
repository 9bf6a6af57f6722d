find_package(GTest REQUIRED)
include(GoogleTest)

add_library(seekd_test_support INTERFACE)
target_include_directories(seekd_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(seekd_test_support INTERFACE
  SEEKD_DATA_DIR="${SEEKD_DATA_DIR}" SEEKD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  SEEKD_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
target_link_libraries(seekd_test_support INTERFACE GTest::gtest GTest::gtest_main seekd_warnings
  seekd_mock)

# One executable per module; tests are registered with CTest one by one.
function(seekd_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE seekd_test_support ${T_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endfunction()

if(TARGET seekd_exporter)
  seekd_test(exporter_test
    SOURCES exporter/rows_test.cpp
    LIBS seekd_exporter seekd_proto nlohmann_json::nlohmann_json)
endif()
seekd_test(core_test
  SOURCES core/status_test.cpp core/log_test.cpp
  LIBS seekd_core seekd_log spdlog::spdlog nlohmann_json::nlohmann_json)
seekd_test(maps_test
  SOURCES maps/occupancy_grid_test.cpp maps/image_codec_test.cpp maps/polygon_test.cpp
    maps/geojson_test.cpp
    maps/costmap_test.cpp maps/path_distance_test.cpp maps/viewpoints_test.cpp
    maps/visibility_test.cpp maps/passages_test.cpp
  LIBS seekd_maps OpenCV::imgcodecs)
seekd_test(planner_test
  SOURCES planner/greedy_test.cpp planner/cost_test.cpp planner/path_oracle_test.cpp
    planner/field_cache_test.cpp
    planner/expected_time_test.cpp planner/belief_test.cpp planner/learning_test.cpp
    planner/team_test.cpp
  LIBS seekd_planner)
seekd_test(search_test
  SOURCES search/strategies_test.cpp search/split_test.cpp
  LIBS seekd_search seekd_sim)
seekd_test(vision_test
  SOURCES vision/recogniser_test.cpp vision/scene_test.cpp vision/model_file_test.cpp
    vision/tflite_graph_test.cpp vision/tflite_net_test.cpp
    vision/ssd_test.cpp vision/category_detector_test.cpp vision/categories_test.cpp
  LIBS seekd_vision OpenCV::imgcodecs OpenCV::imgproc)
seekd_test(hw_test
  SOURCES hw/sim_test.cpp hw/vision_detector_test.cpp hw/category_vision_test.cpp
  LIBS seekd_hw seekd_hw_vision seekd_sim)
# The robot driver protocol: the remote adapter against a driver on a loopback port.
seekd_test(driver_test
  SOURCES drivers/remote_test.cpp drivers/remote_camera_test.cpp
  LIBS seekd_driver seekd_hw_remote seekd_hw_vision seekd_sim OpenCV::imgcodecs)
seekd_test(experiments_test
  SOURCES experiments/statistics_test.cpp experiments/box_plot_test.cpp
    experiments/photo_study_test.cpp experiments/category_study_test.cpp
  LIBS seekd_experiments seekd_detection_study OpenCV::imgcodecs OpenCV::imgproc)
seekd_test(lab_test
  SOURCES experiments/lab_test.cpp experiments/home_generator_test.cpp
    experiments/planner_study_test.cpp experiments/habit_study_test.cpp
    experiments/shelf_study_test.cpp experiments/team_study_test.cpp
  LIBS seekd_lab seekd_homes seekd_planner_study OpenCV::imgcodecs nlohmann_json::nlohmann_json)
seekd_test(storage_test
  SOURCES storage/repositories_test.cpp storage/image_repository_test.cpp
    storage/event_payload_test.cpp
  LIBS seekd_storage)
seekd_test(server_test
  SOURCES server/catalogue_service_test.cpp server/plan_service_test.cpp
    server/search_service_test.cpp server/config_test.cpp server/expected_time_service_test.cpp
    server/instance_lock_test.cpp server/every_method_test.cpp server/disk_full_test.cpp
    server/access_test.cpp server/remote_robot_test.cpp server/detection_service_test.cpp
    server/http_gateway_test.cpp server/memory_service_test.cpp server/metrics_test.cpp
    server/team_search_test.cpp
  LIBS seekd_server seekd_planner seekd_driver seekd_sim_world nlohmann_json::nlohmann_json OpenCV::imgcodecs
    PkgConfig::HTTPLIB SQLite::SQLite3)
# The version seekd_build_info reports.
set_source_files_properties(server/metrics_test.cpp PROPERTIES
  COMPILE_DEFINITIONS SEEKD_TEST_VERSION="${PROJECT_VERSION}")
# The executor and event log on their own threads, without gRPC (also run under TSan).
seekd_test(executor_test
  SOURCES server/executor_test.cpp server/event_log_test.cpp
  LIBS seekd_server)
seekd_test(levels_search_test
  SOURCES server/levels_search_test.cpp
  LIBS seekd_server)

# The committed figures' CSVs, rerun and compared byte for byte (not under the sanitizers:
# their builds are for memory and races, and the lab's code runs there in lab_test).
add_test(NAME figures_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/experiments/figures_test.sh $<TARGET_FILE:seekd-lab>
    ${CMAKE_SOURCE_DIR})
set_tests_properties(figures_test PROPERTIES TIMEOUT 300 LABELS figures)

# The house rule on function length, in the libraries, the experiments and the benchmarks.
find_program(SEEKD_PYTHON3 NAMES python3 REQUIRED)
add_test(NAME function_length_test
  COMMAND ${SEEKD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/style/function_length_test.py
    --source ${CMAKE_SOURCE_DIR})
set_tests_properties(function_length_test PROPERTIES TIMEOUT 60)

# What each library may include and link: the planner is pure, the search engine has no gRPC or
# SQLite in it.
add_test(NAME layering_test
  COMMAND ${SEEKD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/style/layering_test.py
    --source ${CMAKE_SOURCE_DIR})
set_tests_properties(layering_test PROPERTIES TIMEOUT 60)

# Every test suite is named after its file.
add_test(NAME test_names_test
  COMMAND ${SEEKD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/style/test_names_test.py
    --source ${CMAKE_SOURCE_DIR})
set_tests_properties(test_names_test PROPERTIES TIMEOUT 60)

# The caregiver app's words, with Node's test runner (node is on every machine seekd builds on).
find_program(SEEKD_NODE node REQUIRED)
add_test(NAME web_words_test
  COMMAND ${SEEKD_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web/words_test.mjs)
set_tests_properties(web_words_test PROPERTIES TIMEOUT 60)

# The reflection path, as grpcurl uses it, from Python's grpcio against the real binary.
find_program(SEEKD_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SEEKD_PYTHON)
  add_test(NAME reflection_and_cli_test
    COMMAND ${SEEKD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/server/reflection_test.py
      --seekd $<TARGET_FILE:seekd> --seekctl $<TARGET_FILE:seekctl>
      --data ${SEEKD_DATA_DIR} --grpc-proto ${SEEKD_GRPC_PROTO_DIR})
  set_tests_properties(reflection_and_cli_test PROPERTIES TIMEOUT 120)
  # The caregiver app in headless chromium against the real binary (docs/web.md). About a minute.
  add_test(NAME browser_test
    COMMAND ${SEEKD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_test.py
      --seekd $<TARGET_FILE:seekd> --data ${SEEKD_DATA_DIR})
  set_tests_properties(browser_test PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
  # Faults injected into the real binary: 20 kill -9 rounds, a second server on the database,
  # seekctl watching across a shutdown (about a minute); then a full tmpfs, its own test so
  # that a machine that cannot mount one reports it as skipped (under CI it fails instead).
  set(_fault_args --seekd $<TARGET_FILE:seekd> --seekctl $<TARGET_FILE:seekctl>
    --data ${SEEKD_DATA_DIR} --proto ${CMAKE_SOURCE_DIR}/proto)
  add_test(NAME fault_test
    COMMAND ${SEEKD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/faults/fault_test.py ${_fault_args}
      --cases crash,two,shutdown --rounds 20)
  set_tests_properties(fault_test PROPERTIES TIMEOUT 600 LABELS slow)
  add_test(NAME fault_disk_full_test
    COMMAND ${SEEKD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/faults/fault_test.py ${_fault_args}
      --cases disk-full)
  set_tests_properties(fault_disk_full_test PROPERTIES
    TIMEOUT 300 LABELS slow SKIP_RETURN_CODE 77)
  # Operations: Debian's Prometheus scraping seekd (PromQL through its API), and seekd-export
  # into a temporary PostgreSQL cluster across kill -9 of all three (docs/operations.md; about
  # a minute, labelled slow).
  # Skipped, with the reason, where Prometheus or PostgreSQL 15 is not installed.
  add_test(NAME prometheus_test
    COMMAND ${SEEKD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/operations/prometheus_test.py
      --seekd $<TARGET_FILE:seekd> --data ${SEEKD_DATA_DIR} --proto ${CMAKE_SOURCE_DIR}/proto)
  set_tests_properties(prometheus_test PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
  if(TARGET seekd-export)
    add_test(NAME export_test
      COMMAND ${SEEKD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/operations/export_test.py
        --seekd $<TARGET_FILE:seekd> --exporter $<TARGET_FILE:seekd-export>
        --data ${SEEKD_DATA_DIR} --proto ${CMAKE_SOURCE_DIR}/proto
        --docs ${CMAKE_SOURCE_DIR}/docs/operations.md)
    set_tests_properties(export_test PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS slow)
    # The export-lag study for a moment (4 robots, 5 s): scripts/export-lag.py keeps working.
    add_test(NAME export_lag_smoke_test
      COMMAND ${SEEKD_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/export-lag.py --smoke
        --build ${CMAKE_BINARY_DIR})
    set_tests_properties(export_lag_smoke_test PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
  endif()
  # Robots behind driver processes: seekd-sim-driver and the Python example driver, seekd
  # killed and drivers killed mid-search (about 20 s).
  add_test(NAME driver_process_test
    COMMAND ${SEEKD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/drivers/driver_process_test.py
      --seekd $<TARGET_FILE:seekd> --seekctl $<TARGET_FILE:seekctl>
      --sim-driver $<TARGET_FILE:seekd-sim-driver> --data ${SEEKD_DATA_DIR}
      --proto ${CMAKE_SOURCE_DIR}/proto --example ${CMAKE_SOURCE_DIR}/drivers/python/example_driver.py
      --cert-script ${CMAKE_SOURCE_DIR}/scripts/seekd-cert.sh --models ${CMAKE_SOURCE_DIR}/models)
  set_tests_properties(driver_process_test PROPERTIES TIMEOUT 300)
  # seekd on a ROS 1 robot: rosmaster, the test robot node and seekd-ros1-driver (skipped, with
  # the reason, where ROS 1 is not installed; scripts/install-deps.sh installs it).
  if(TARGET seekd-ros1-driver)
    set(_ros1_driver $<TARGET_FILE:seekd-ros1-driver>)
  else()
    set(_ros1_driver /nonexistent/seekd-ros1-driver)
  endif()
  if(NOT SEEKD_SANITIZE)
  add_test(NAME ros1_driver_test
    COMMAND ${SEEKD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/drivers/ros1/ros1_driver_test.py
      --seekd $<TARGET_FILE:seekd> --seekctl $<TARGET_FILE:seekctl>
      --ros1-driver ${_ros1_driver} --data ${SEEKD_DATA_DIR} --proto ${CMAKE_SOURCE_DIR}/proto)
  set_tests_properties(ros1_driver_test PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
  endif()
endif()

# The container image and compose stack, end to end (scripts/container-test.sh). Slow (it builds
# the image), so it runs alone and carries the label 'slow': `scripts/test.sh --quick` leaves
# it out. Skipped, with the reason printed, where no container engine can be set up.
# With seekd-export built, the operations overlay (Prometheus, PostgreSQL, the exporter) too.
set(_container_export "")
if(TARGET seekd-export)
  set(_container_export $<TARGET_FILE:seekd-export>)
endif()
add_test(NAME container_test
  COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/container-test.sh $<TARGET_FILE:seekd>
    $<TARGET_FILE:seekctl> ${_container_export})
set_tests_properties(container_test PROPERTIES
  TIMEOUT 2400 RUN_SERIAL TRUE SKIP_RETURN_CODE 77 LABELS slow)

# The systemd unit parses and names only what systemd knows (systemd-analyze verify).
find_program(SEEKD_SYSTEMD_ANALYZE systemd-analyze)
if(SEEKD_SYSTEMD_ANALYZE)
  add_test(NAME systemd_unit_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/systemd_unit_test.sh
      ${SEEKD_SYSTEMD_ANALYZE} ${CMAKE_SOURCE_DIR}/packaging/systemd/seekd.service
      $<TARGET_FILE:seekd>)
endif()

# The load study's every row for a moment (scripts/load-study.sh --smoke): the load generator,
# the baseline server and seekd on loopback ports, nothing written.
if(SEEKD_BUILD_BENCH)
  add_test(NAME load_study_smoke_test
    COMMAND ${CMAKE_COMMAND} -E env SEEKD_NO_BUILD=1 BUILD_DIR=${CMAKE_BINARY_DIR}
      bash ${CMAKE_SOURCE_DIR}/scripts/load-study.sh --smoke)
  set_tests_properties(load_study_smoke_test PROPERTIES TIMEOUT 300)
endif()
