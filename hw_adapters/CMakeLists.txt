# The hardware layer: the robot, detector and camera interfaces, the guard around them and the
# readers of configuration values.
add_library(seekd_hw
  src/camera.cpp
  src/config_values.cpp
  src/guarded.cpp
)
target_include_directories(seekd_hw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_hw PUBLIC seekd_core seekd_maps Eigen3::Eigen Threads::Threads yaml-cpp
  PRIVATE seekd_warnings fmt::fmt)

# The simulator (src/sim, seekd/hw/sim): the robot, its rendered camera and its configuration.
add_library(seekd_sim src/sim/robot.cpp src/sim/camera.cpp src/sim/config.cpp)
target_link_libraries(seekd_sim PUBLIC seekd_hw seekd_vision
  PRIVATE seekd_warnings fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json)

# The `remote` adapter: the client of the robot driver protocol (gRPC), apart from seekd_hw so
# that the simulator and the experiments need no gRPC.
add_library(seekd_hw_remote src/remote.cpp src/remote_config.cpp)
target_link_libraries(seekd_hw_remote PUBLIC seekd_hw seekd_driver_proto
  PRIVATE seekd_warnings spdlog::spdlog gRPC::grpc++)

# Image-based detection (OpenCV through seekd_vision; no gRPC).
add_library(seekd_hw_vision src/vision.cpp)
target_link_libraries(seekd_hw_vision PUBLIC seekd_hw seekd_vision
  PRIVATE seekd_warnings spdlog::spdlog nlohmann_json::nlohmann_json)
