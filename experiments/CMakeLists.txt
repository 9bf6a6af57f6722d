# The experiments' pieces (issue 5). For now: the statistics and the box plots the reports use.
add_library(seekd_experiments src/statistics.cpp src/box_plot.cpp)
target_include_directories(seekd_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_experiments PRIVATE seekd_warnings OpenCV::imgcodecs OpenCV::imgproc)
