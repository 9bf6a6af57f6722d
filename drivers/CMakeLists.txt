# Robot drivers: processes that serve the robot driver protocol (proto/seekd/driver/v1) for one
# robot each. seekd_driver is the protocol's server side around any RobotAdapter.
add_library(seekd_driver src/service.cpp src/sim_world.cpp)
target_include_directories(seekd_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_driver PUBLIC seekd_hw seekd_maps seekd_driver_proto gRPC::grpc++
  PRIVATE seekd_warnings spdlog::spdlog yaml-cpp)

# The simulator as a driver: the same robot as `adapter: sim`, in its own process.
add_executable(seekd-sim-driver src/sim_driver_main.cpp)
target_link_libraries(seekd-sim-driver PRIVATE seekd_driver seekd_server seekd_warnings
  spdlog::spdlog CLI11::CLI11 yaml-cpp)
