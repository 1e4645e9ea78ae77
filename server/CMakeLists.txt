# gsphd: the gRPC job server. gsph_server_lib holds everything but main, for the tests.
find_package(SQLite3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenSSL REQUIRED)  # libcrypto: SHA-256 of uploaded inputs (gRPC links it already)

add_library(gsph_server_lib STATIC job_store.cpp job_runner.cpp final_verdict.cpp job_manager.cpp cost_model.cpp job_watch.cpp input_store.cpp tokens.cpp convert.cpp status.cpp service.cpp
                                   mpi_progress.cpp mpi_launch.cpp)
target_include_directories(gsph_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gsph_server_lib PUBLIC gsph_core gsph_proto gRPC::grpc++ gRPC::grpc++_reflection SQLite::SQLite3
                                              OpenSSL::Crypto
                                              spdlog::spdlog)

add_executable(gsphd main.cpp)
target_link_libraries(gsphd PRIVATE gsph_server_lib CLI11::CLI11)
if(GSPH_MPI)
  target_compile_definitions(gsphd PRIVATE GSPH_WITH_MPI_WORKER=1)  # jobs with ranks > 1 (mpi_launch.hpp)
endif()

if(GSPH_MPI)
  add_executable(gsph-mpi-worker mpi_worker.cpp)
  target_link_libraries(gsph-mpi-worker PRIVATE gsph_server_lib gsph_mpi)
endif()
