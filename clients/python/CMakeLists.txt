# The Python client: the gsph.v1 modules generated from proto/ (protoc with grpc_python_plugin,
# both from protobuf-compiler-grpc) next to a copy of the gsph_client package, in this build
# folder (build/release/clients/python): put it on PYTHONPATH. Running it needs python3-grpcio.
find_program(GSPH_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(py_out ${CMAKE_CURRENT_BINARY_DIR})
set(py_proto ${PROJECT_SOURCE_DIR}/proto/gsph/v1/gsph.proto)
set(py_generated ${py_out}/gsph/v1/gsph_pb2.py ${py_out}/gsph/v1/gsph_pb2_grpc.py)
add_custom_command(
  OUTPUT ${py_generated}
  COMMAND protobuf::protoc --proto_path=${PROJECT_SOURCE_DIR}/proto --python_out=${py_out} --grpc_out=${py_out}
          --plugin=protoc-gen-grpc=${GSPH_GRPC_PYTHON_PLUGIN} ${py_proto}
  DEPENDS ${py_proto}
  COMMENT "protoc gsph.proto (Python)")
file(GLOB py_package CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gsph_client/*.py)
set(py_copied)
foreach(src ${py_package})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${py_out}/gsph_client/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${src} ${py_out}/gsph_client/${name}
                     DEPENDS ${src})
  list(APPEND py_copied ${py_out}/gsph_client/${name})
endforeach()
add_custom_target(gsph_python_client ALL DEPENDS ${py_generated} ${py_copied})
