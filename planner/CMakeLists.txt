add_library(seekd_planner
  src/belief.cpp
  src/learning.cpp
  src/cost.cpp
  src/expected_time.cpp
  src/greedy.cpp
  src/path_oracle.cpp
  src/field_cache.cpp
  src/strategy.cpp
  src/team.cpp
)
target_include_directories(seekd_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_planner PUBLIC seekd_core seekd_maps Eigen3::Eigen PRIVATE seekd_warnings)
