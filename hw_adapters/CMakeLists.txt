add_library(seekd_hw
  src/guarded.cpp
  src/mock.cpp
  src/sim.cpp
)
target_include_directories(seekd_hw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_hw PUBLIC seekd_core seekd_maps Eigen3::Eigen Threads::Threads
  PRIVATE seekd_warnings)
