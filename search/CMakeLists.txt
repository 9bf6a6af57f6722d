# The search engine: how the robot searches a location once it is there (the strategies). It
# drives robots through the hardware interfaces only; no gRPC and no SQLite.
add_library(seekd_search src/strategies.cpp)
target_include_directories(seekd_search PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_search PUBLIC seekd_core seekd_maps seekd_planner seekd_hw
  PRIVATE seekd_warnings)
