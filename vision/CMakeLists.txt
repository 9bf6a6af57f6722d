# Recognition and the simulated camera's renderer: OpenCV (not its imgcodecs, see codec.hpp),
# Eigen, libpng through seekd_maps and libjpeg-turbo; no gRPC, no SQLite.
add_library(seekd_vision
  src/recogniser.cpp
  src/scene.cpp
  src/snapshot.cpp
  src/memory.cpp
  src/codec.cpp
  src/model_file.cpp
)
target_include_directories(seekd_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
target_link_libraries(seekd_vision
  PUBLIC seekd_core Eigen3::Eigen OpenCV::core
  PRIVATE seekd_warnings seekd_maps OpenCV::imgproc OpenCV::features2d OpenCV::calib3d
    PkgConfig::TURBOJPEG OpenSSL::Crypto)
