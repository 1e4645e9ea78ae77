# libFuzzer targets (clang only, with ASan + UBSan): the job-spec path of SubmitJob (protobuf JSON
# mapping and binary protobuf -> toRunSpec -> particle limit -> buildSetup, plus the stored-spec
# round trip used on restart) and the HDF5 loader of the initial_conditions scene.
# Configure: CXX=clang++-14 CC=clang-14 cmake -S . -B build-fuzz -DGSPH_BUILD_FUZZ=ON
#            -DGSPH_BUILD_TESTS=OFF -DGSPH_BUILD_BENCH=OFF -DGSPH_MPI=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
# Run: fuzz/run_ci.sh (60 s each) or fuzz/run_ci.sh 600 (the 10-minute runs of docs/guarantees.md).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "GSPH_BUILD_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14 CC=clang-14")
endif()
if(NOT TARGET gsph_proto)
  message(FATAL_ERROR "GSPH_BUILD_FUZZ needs GSPH_BUILD_SERVICE=ON (the conversion code lives in server/)")
endif()

set(GSPH_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# The server's proto <-> core conversion (server/convert.cpp) on its own, without the gRPC service.
add_library(gsph_fuzz_convert STATIC ${PROJECT_SOURCE_DIR}/server/convert.cpp)
target_include_directories(gsph_fuzz_convert PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(gsph_fuzz_convert PUBLIC gsph_core gsph_proto)
# Instrument the code under test (coverage + sanitizers); the fuzz programs add libFuzzer's main.
foreach(t gsph_core gsph_proto gsph_fuzz_convert)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link ${GSPH_SANITIZE})
endforeach()

find_package(HDF5 REQUIRED COMPONENTS C)
foreach(name jobspec_json jobspec_proto ic_hdf5)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${GSPH_SANITIZE})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${GSPH_SANITIZE})
  target_link_libraries(fuzz_${name} PRIVATE gsph_fuzz_convert hdf5::hdf5)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
