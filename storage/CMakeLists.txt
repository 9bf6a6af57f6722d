# Migrations are compiled in: each storage/migrations/NNNN_name.sql becomes one entry.
file(GLOB SEEKD_MIGRATION_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/migrations/*.sql)
list(SORT SEEKD_MIGRATION_FILES)
set(_entries "")
foreach(f ${SEEKD_MIGRATION_FILES})
  get_filename_component(_name ${f} NAME_WE)
  string(REGEX MATCH "^([0-9]+)_(.*)$" _ ${_name})
  set(_version ${CMAKE_MATCH_1})
  math(EXPR _version "${_version} + 0")
  file(READ ${f} _sql)
  string(APPEND _entries "    {${_version}, \"${CMAKE_MATCH_2}\", R\"seekdsql(${_sql})seekdsql\"},\n")
endforeach()
configure_file(src/migrations.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/migrations.cpp @ONLY)

# What the repositories store and return (records.hpp), without SQLite: the search engine plans
# on these.
add_library(seekd_records src/records.cpp)
target_include_directories(seekd_records PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_records PUBLIC seekd_core seekd_maps PRIVATE seekd_warnings)

add_library(seekd_storage
  src/database.cpp
  src/internal.cpp
  src/map_repository.cpp
  src/location_repository.cpp
  src/object_repository.cpp
  src/search_repository.cpp
  src/event_payload.cpp
  src/token_repository.cpp
  src/image_repository.cpp
  src/memory_repository.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/migrations.cpp
)
target_include_directories(seekd_storage PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seekd_storage
  PUBLIC seekd_core seekd_maps seekd_records
  PRIVATE seekd_warnings SQLite::SQLite3 spdlog::spdlog nlohmann_json::nlohmann_json)
