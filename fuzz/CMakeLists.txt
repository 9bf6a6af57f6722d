# libFuzzer targets: SEEKD_BUILD_FUZZERS=ON with clang (scripts/sanitize.sh builds and runs
# them; `FUZZ_SECONDS=600 scripts/sanitize.sh fuzz` runs them for longer). Each reads one input and must neither crash,
# leak, trip a sanitizer, nor throw. Seed corpora are in corpus/<target>/.
function(seekd_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE seekd_warnings ${ARGN})
endfunction()

seekd_fuzzer(fuzz_map_import seekd_maps)
seekd_fuzzer(fuzz_geojson seekd_maps)
seekd_fuzzer(fuzz_polygon seekd_maps)
seekd_fuzzer(fuzz_config seekd_server)
seekd_fuzzer(fuzz_requests seekd_server)
# The request converters are internal to the server library.
target_include_directories(fuzz_requests PRIVATE ${CMAKE_SOURCE_DIR}/server/src)
seekd_fuzzer(fuzz_image seekd_vision)
seekd_fuzzer(fuzz_tflite seekd_vision)
