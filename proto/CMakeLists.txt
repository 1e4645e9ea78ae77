# gsph_proto: the gsph.v1 messages and service stubs (plus grpc.health.v1 for the client),
# generated once and linked by both server and client.
set(CMAKE_FIND_PACKAGE_TARGETS_GLOBAL ON)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

set(GSPH_PROTOS gsph/v1/gsph.proto grpc/health/v1/health.proto)
set(GSPH_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${GSPH_PROTO_OUT})
set(GSPH_PROTO_SRCS)
foreach(proto ${GSPH_PROTOS})
  string(REGEX REPLACE "\\.proto$" "" base ${proto})
  set(outs ${GSPH_PROTO_OUT}/${base}.pb.cc ${GSPH_PROTO_OUT}/${base}.pb.h
           ${GSPH_PROTO_OUT}/${base}.grpc.pb.cc ${GSPH_PROTO_OUT}/${base}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${GSPH_PROTO_OUT}
            --grpc_out=${GSPH_PROTO_OUT} --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
            ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    COMMENT "protoc ${proto}")
  list(APPEND GSPH_PROTO_SRCS ${outs})
endforeach()

add_library(gsph_proto STATIC ${GSPH_PROTO_SRCS})
target_include_directories(gsph_proto PUBLIC ${GSPH_PROTO_OUT})
target_link_libraries(gsph_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_compile_options(gsph_proto PRIVATE -Wno-unused-parameter)
