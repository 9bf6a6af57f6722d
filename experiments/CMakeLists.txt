# The experiments' pieces (issue 5). For now: the statistics the reports use.
add_library(seekd_experiments src/statistics.cpp)
target_include_directories(seekd_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_experiments PRIVATE seekd_warnings)
