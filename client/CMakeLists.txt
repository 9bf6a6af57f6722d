# How a client reaches seekd (TLS, tokens) and reports a failed call: seekctl's, and
# seekd-export's.
add_library(seekd_client_access src/access.cpp src/errors.cpp src/table.cpp)
target_include_directories(seekd_client_access PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(seekd_client_access PUBLIC seekd_proto gRPC::grpc++ CLI11::CLI11
  PRIVATE seekd_core seekd_warnings)

add_executable(seekctl src/main.cpp src/seekctl.cpp src/plan_drawing.cpp
  src/search_commands.cpp src/image_commands.cpp src/health_command.cpp
  src/where_command.cpp)
target_link_libraries(seekctl PRIVATE seekd_client_access seekd_proto seekd_maps seekd_warnings
  gRPC::grpc++ CLI11::CLI11 yaml-cpp OpenCV::imgproc)
