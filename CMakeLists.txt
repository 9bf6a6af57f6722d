cmake_minimum_required(VERSION 3.22)
project(seekd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(SEEKD_BUILD_TESTS "Build the tests" ON)
option(SEEKD_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(SEEKD_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
# Sanitizers for the whole build, e.g. "address,undefined" or "thread" (scripts/sanitize.sh).
set(SEEKD_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target")

# ccache, keyed on paths relative to the source folder, so that a clone in another folder (a CI
# run's) reuses what this one compiled; debug information names files relative to it too.
option(SEEKD_CCACHE "Compile through ccache when it is installed" ON)
find_program(SEEKD_CCACHE_PROGRAM ccache)
if(SEEKD_CCACHE AND SEEKD_CCACHE_PROGRAM)
  set(_launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1
    CCACHE_MAXSIZE=20G CCACHE_SLOPPINESS=pch_defines,time_macros ${SEEKD_CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${_launcher})
  set(CMAKE_C_COMPILER_LAUNCHER ${_launcher})
  add_compile_options(-fdebug-prefix-map=${CMAKE_SOURCE_DIR}=.)
endif()

if(SEEKD_SANITIZE)
  add_compile_options(-fsanitize=${SEEKD_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SEEKD_SANITIZE})
endif()
if(SEEKD_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SEEKD_BUILD_FUZZERS needs clang (e.g. CXX=clang++-14)")
  endif()
  # Every library gets libFuzzer's coverage; only the fuzz targets link its main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Tests, benchmarks and experiments read the reference homes from the repository's data/.
set(SEEKD_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data"
    CACHE PATH "Folder with the reference maps, annotations and scenarios")

find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCVParts REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(PNG REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

# Log lines name their caller as a path in the repository (server/src/executor.cpp:106).
add_compile_options(-fmacro-prefix-map=${CMAKE_SOURCE_DIR}/=)

# Warnings apply to our own targets only.
add_library(seekd_warnings INTERFACE)
target_compile_options(seekd_warnings INTERFACE -Wall -Wextra -Wpedantic)

add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(maps)
add_subdirectory(vision)
add_subdirectory(hw_adapters)
add_subdirectory(planner)
add_subdirectory(search)
add_subdirectory(storage)
add_subdirectory(server)
add_subdirectory(drivers)
add_subdirectory(client)
add_subdirectory(exporter)
add_subdirectory(experiments)

if(SEEKD_BUILD_TESTS OR SEEKD_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()

if(SEEKD_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(SEEKD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SEEKD_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
