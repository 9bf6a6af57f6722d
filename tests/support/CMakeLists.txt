# The scripted robot and detector of the service tests and the driver benchmark: a mock stands
# only at the hardware boundary, and only tests and benchmarks link it.
add_library(seekd_mock STATIC mock_robot.cpp)
target_include_directories(seekd_mock PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(seekd_mock PUBLIC seekd_hw PRIVATE seekd_warnings)
