# All of the API's generated code lives in one target that everything links.
set(SEEKD_PROTOS
  seekd/v1/access.proto
  seekd/v1/common.proto
  seekd/v1/maps.proto
  seekd/v1/locations.proto
  seekd/v1/objects.proto
  seekd/v1/search.proto
  seekd/v1/robots.proto
  seekd/v1/tokens.proto
  seekd/v1/operations.proto
)
# The standard health proto is compiled in too, so that reflection can describe
# grpc.health.v1.Health (the default health service does not register its descriptor).
set(SEEKD_GRPC_PROTO_DIR /usr/share/grpc-proto CACHE PATH "Debian grpc-proto's folder")

set(_gen ${CMAKE_CURRENT_BINARY_DIR})
set(_srcs)
set(_hdrs)
get_target_property(_grpc_plugin gRPC::grpc_cpp_plugin LOCATION)

function(seekd_protoc proto_dir proto)
  get_filename_component(_we ${proto} NAME_WE)
  get_filename_component(_dir ${proto} DIRECTORY)
  set(_out ${_gen}/${_dir}/${_we})
  add_custom_command(
    OUTPUT ${_out}.pb.cc ${_out}.pb.h ${_out}.grpc.pb.cc ${_out}.grpc.pb.h
    COMMAND protobuf::protoc
      --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --proto_path=${proto_dir}
      --cpp_out=${_gen} --grpc_out=${_gen}
      --plugin=protoc-gen-grpc=${_grpc_plugin}
      ${proto_dir}/${proto}
    DEPENDS ${proto_dir}/${proto} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "protoc ${proto}")
  set(_srcs ${_srcs} ${_out}.pb.cc ${_out}.grpc.pb.cc PARENT_SCOPE)
endfunction()

foreach(p ${SEEKD_PROTOS})
  seekd_protoc(${CMAKE_CURRENT_SOURCE_DIR} ${p})
endforeach()
seekd_protoc(${SEEKD_GRPC_PROTO_DIR} grpc/health/v1/health.proto)

add_library(seekd_proto STATIC ${_srcs})
target_include_directories(seekd_proto PUBLIC ${_gen})
target_link_libraries(seekd_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# The robot driver protocol stands apart: drivers need none of the service API.
set(_srcs)
seekd_protoc(${CMAKE_CURRENT_SOURCE_DIR} seekd/driver/v1/driver.proto)
add_library(seekd_driver_proto STATIC ${_srcs})
target_include_directories(seekd_driver_proto PUBLIC ${_gen})
target_link_libraries(seekd_driver_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
