add_library(seekd_hw
  src/camera.cpp
  src/config_values.cpp
  src/guarded.cpp
  src/sim.cpp
)
target_include_directories(seekd_hw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_hw PUBLIC seekd_core seekd_maps Eigen3::Eigen Threads::Threads yaml-cpp
  PRIVATE seekd_warnings fmt::fmt)

# The `remote` adapter: the client of the robot driver protocol (gRPC), apart from seekd_hw so
# that the simulator and the experiments need no gRPC.
add_library(seekd_hw_remote src/remote.cpp src/remote_config.cpp)
target_link_libraries(seekd_hw_remote PUBLIC seekd_hw seekd_driver_proto
  PRIVATE seekd_warnings spdlog::spdlog gRPC::grpc++)

# Image-based detection and the simulator's camera (OpenCV through seekd_vision; no gRPC).
add_library(seekd_hw_vision src/vision.cpp src/sim_config.cpp)
target_link_libraries(seekd_hw_vision PUBLIC seekd_hw seekd_vision
  PRIVATE seekd_warnings spdlog::spdlog nlohmann_json::nlohmann_json)
