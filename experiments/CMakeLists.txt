# The paper's experiments in simulation: statistics, box plots and the runner.
add_library(seekd_experiments src/statistics.cpp src/box_plot.cpp)
target_include_directories(seekd_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_experiments PRIVATE seekd_warnings OpenCV::imgcodecs OpenCV::imgproc)

# Random homes (no gRPC, no SQLite): for the home study and the planner benchmarks.
add_library(seekd_homes src/home_generator.cpp src/home_export.cpp)
target_include_directories(seekd_homes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_homes PUBLIC seekd_maps
  PRIVATE seekd_warnings nlohmann_json::nlohmann_json OpenCV::imgcodecs OpenCV::imgproc)

# The paper's greedy orders against the expected-time optimum on generated homes.
add_library(seekd_planner_study src/planner_study.cpp src/habit_study.cpp)
target_include_directories(seekd_planner_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_planner_study PUBLIC seekd_homes seekd_planner seekd_experiments
  PRIVATE seekd_warnings)

# The detector on generated frames.
add_library(seekd_detection_study src/detection_study.cpp src/detection_report.cpp
  src/photo_study.cpp src/photo_report.cpp src/category_study.cpp src/category_report.cpp)
target_include_directories(seekd_detection_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_detection_study PUBLIC seekd_vision seekd_experiments
  PRIVATE seekd_warnings nlohmann_json::nlohmann_json OpenCV::imgcodecs OpenCV::imgproc
  OpenCV::calib3d fmt::fmt)

# The runner drives the server's executor in-process, on the simulator's virtual clock.
add_library(seekd_lab src/lab.cpp src/shelf_study.cpp src/team_study.cpp
  src/team_simulation.cpp)
target_include_directories(seekd_lab PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_lab PUBLIC seekd_experiments seekd_homes seekd_server seekd_planner_study
  PRIVATE seekd_warnings nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt)

add_executable(seekd-lab lab/main.cpp)
target_link_libraries(seekd-lab PRIVATE seekd_lab seekd_planner_study seekd_detection_study seekd_warnings
  CLI11::CLI11 spdlog::spdlog OpenCV::imgcodecs)
