# Robot drivers: processes that serve the robot driver protocol (proto/seekd/driver/v1) for one
# robot each. seekd_driver is the protocol's server side around any RobotAdapter.
add_library(seekd_driver src/service.cpp src/serve.cpp)
target_include_directories(seekd_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_driver PUBLIC seekd_hw seekd_maps seekd_driver_proto gRPC::grpc++
  PRIVATE seekd_warnings spdlog::spdlog yaml-cpp)

# The simulator's world as seekd-sim-driver loads it (a map_server YAML and its furniture).
add_library(seekd_sim_world src/sim_world.cpp)
target_include_directories(seekd_sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_sim_world PUBLIC seekd_sim seekd_maps PRIVATE seekd_warnings yaml-cpp)

# The simulator as a driver: the same robot as `adapter: sim`, in its own process.
add_executable(seekd-sim-driver src/sim_driver_main.cpp)
target_link_libraries(seekd-sim-driver PRIVATE seekd_driver seekd_sim_world seekd_sim
  OpenCV::imgcodecs seekd_warnings
  spdlog::spdlog CLI11::CLI11 yaml-cpp)

# The ROS 1 driver, built when Debian's ROS 1 packages are there (scripts/deps/ros1.txt), but
# not in sanitizer builds: ROS's own libraries are not instrumented, and its test runs in the
# main build.
find_package(PkgConfig)
if(PkgConfig_FOUND AND NOT SEEKD_SANITIZE)
  pkg_check_modules(ROS1 IMPORTED_TARGET roscpp actionlib move_base_msgs tf2_ros cv_bridge
    sensor_msgs nav_msgs geometry_msgs)
endif()
if(ROS1_FOUND)
  # ROS 1's message headers need C++17; the backend keeps them apart from seekd's C++20.
  add_library(seekd_ros1_backend STATIC ros1/ros1_backend.cpp)
  set_target_properties(seekd_ros1_backend PROPERTIES CXX_STANDARD 17)
  target_link_libraries(seekd_ros1_backend PRIVATE PkgConfig::ROS1 OpenCV::imgcodecs)
  add_executable(seekd-ros1-driver ros1/main.cpp ros1/ros1_robot.cpp)
  target_link_libraries(seekd-ros1-driver PRIVATE seekd_driver seekd_ros1_backend seekd_warnings
    spdlog::spdlog)
  message(STATUS "seekd-ros1-driver: building (ROS 1 found)")
else()
  message(STATUS "seekd-ros1-driver: not built (install scripts/deps/ros1.txt's packages)")
endif()
