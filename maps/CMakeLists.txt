add_library(seekd_maps
  src/occupancy_grid.cpp
  src/image_codec.cpp
  src/polygon.cpp
  src/self_contact.cpp
  src/geojson.cpp
  src/costmap.cpp
  src/passages.cpp
  src/path_distance.cpp
  src/viewpoints.cpp
  src/visibility.cpp
  src/map_picture.cpp
)
target_include_directories(seekd_maps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_maps
  PUBLIC seekd_core Eigen3::Eigen OpenCV::core
  PRIVATE seekd_warnings PNG::PNG OpenCV::imgproc yaml-cpp nlohmann_json::nlohmann_json)
