# gsphd: the gRPC job server. gsph_server_lib holds everything but main, for the tests.
find_package(SQLite3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenSSL REQUIRED)  # libcrypto: SHA-256 of uploaded inputs (gRPC links it already)

# Built from the same objects twice where the MPI worker takes the parallel HDF5 (CMakeLists.txt):
# gsph_server_lib on gsph_core, gsph_server_lib_parallel_hdf5 on gsph_core_parallel_hdf5.
add_library(gsph_server_objects OBJECT job_store.cpp job_runner.cpp final_verdict.cpp job_manager.cpp cost_model.cpp job_watch.cpp input_store.cpp tokens.cpp convert.cpp status.cpp service.cpp
                                       mpi_progress.cpp mpi_launch.cpp)
function(gsph_server_usage name core)
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${core} gsph_proto gRPC::grpc++ gRPC::grpc++_reflection SQLite::SQLite3
                                       OpenSSL::Crypto spdlog::spdlog)
endfunction()
gsph_server_usage(gsph_server_objects gsph_core)
add_library(gsph_server_lib STATIC $<TARGET_OBJECTS:gsph_server_objects>)
gsph_server_usage(gsph_server_lib gsph_core)

add_executable(gsphd main.cpp)
target_link_libraries(gsphd PRIVATE gsph_server_lib CLI11::CLI11)
if(GSPH_MPI)
  target_compile_definitions(gsphd PRIVATE GSPH_WITH_MPI_WORKER=1)  # jobs with ranks > 1 (mpi_launch.hpp)
endif()

if(GSPH_MPI)
  add_executable(gsph-mpi-worker mpi_worker.cpp)
  if(GSPH_PARALLEL_HDF5)
    add_library(gsph_server_lib_parallel_hdf5 STATIC $<TARGET_OBJECTS:gsph_server_objects>)
    gsph_server_usage(gsph_server_lib_parallel_hdf5 gsph_core_parallel_hdf5)
    target_link_libraries(gsph-mpi-worker PRIVATE gsph_server_lib_parallel_hdf5 gsph_mpi)
  else()
    target_link_libraries(gsph-mpi-worker PRIVATE gsph_server_lib gsph_mpi)
  endif()
endif()
