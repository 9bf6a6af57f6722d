# The search engine: planning a search on a world loaded once, and how the robot searches a
# location once it is there (the strategies). It drives robots through the hardware interfaces
# only and tells its events through a sink; no gRPC and no SQLite.
add_library(seekd_search
  src/planning.cpp
  src/crew.cpp
  src/strategies.cpp
  src/recorder.cpp
  src/pose_reporter.cpp
  src/navigator.cpp
  src/search_run.cpp)
target_include_directories(seekd_search PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_search PUBLIC seekd_core seekd_log seekd_maps seekd_planner seekd_hw seekd_records
  PRIVATE seekd_warnings spdlog::spdlog)
