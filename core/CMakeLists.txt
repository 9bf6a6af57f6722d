add_library(seekd_core INTERFACE)
target_include_directories(seekd_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(seekd_core INTERFACE cxx_std_20)
target_link_libraries(seekd_core INTERFACE Eigen3::Eigen)

# Logging's formats (text, or JSON for log shippers) and each thread's search and RPC.
add_library(seekd_log src/log.cpp)
target_link_libraries(seekd_log PUBLIC seekd_core PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json
  seekd_warnings)
