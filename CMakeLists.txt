# gsph: Godunov SPH engine (core/), gRPC service (proto/, server/, client/), tests and benchmarks.
cmake_minimum_required(VERSION 3.25)
project(gsph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GSPH_BUILD_SERVICE "Build the gRPC server and client" ON)
option(GSPH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GSPH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GSPH_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang, ASan + UBSan)" OFF)
find_package(MPI QUIET COMPONENTS CXX)
option(GSPH_MPI "Build the distributed run (core/mpi, gsph-mpi-worker) over MPI; on when MPI is found" ${MPI_CXX_FOUND})
option(GSPH_WERROR "Treat compiler warnings in gsph's own code as errors (scripts/test.sh turns it on)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
# The serial HDF5 (thread-safe in Debian: gsphd writes from several job threads) for every target
# but gsph-mpi-worker, which takes the parallel HDF5 of libhdf5-openmpi-dev where it is installed
# (not thread-safe; one writer thread per rank) and then writes a multi-rank job's files from all
# ranks (core/mpi/src/parallel_snapshot.cpp); without it rank 0 writes what it gathered. No
# process loads both: core and server are built twice from the same objects (core/CMakeLists.txt,
# server/CMakeLists.txt). Only the C API is used.
find_package(HDF5 REQUIRED COMPONENTS C)
set(GSPH_PARALLEL_HDF5 OFF)
if(GSPH_MPI)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GSPH_HDF5_PARALLEL IMPORTED_TARGET hdf5-openmpi)
  if(GSPH_HDF5_PARALLEL_FOUND)
    set(GSPH_PARALLEL_HDF5 ON)
  endif()
endif()
message(STATUS "gsph: MPI ${GSPH_MPI}, parallel HDF5 ${GSPH_PARALLEL_HDF5}")
find_package(spdlog REQUIRED)
find_package(hwy REQUIRED)  # run-time-dispatched SIMD (core/src/simd)
if(GSPH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)  # only gsph_mpi and gsph-mpi-worker link it
endif()

# Warnings for every project target; Eigen, HDF5, gRPC and GoogleTest come in through imported
# targets, whose include directories are SYSTEM (not warned about). gsph/eigen.hpp silences GCC's
# false positives inside Eigen that are issued after inlining.
add_compile_options(-Wall -Wextra)
if(GSPH_WERROR)
  add_compile_options(-Werror)
endif()

add_subdirectory(core)
add_subdirectory(tools)
if(GSPH_BUILD_SERVICE)
  add_subdirectory(proto)
  add_subdirectory(server)
  add_subdirectory(client)
  add_subdirectory(clients/python)
endif()
if(GSPH_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(GSPH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(GSPH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
