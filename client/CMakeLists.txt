add_executable(seekctl src/main.cpp src/seekctl.cpp src/table.cpp src/plan_drawing.cpp
  src/search_commands.cpp src/image_commands.cpp src/errors.cpp src/health_command.cpp src/access.cpp
  src/where_command.cpp)
target_link_libraries(seekctl PRIVATE seekd_proto seekd_maps seekd_warnings gRPC::grpc++ CLI11::CLI11 yaml-cpp
  OpenCV::imgproc)
