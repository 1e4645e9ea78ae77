# gsph_core: all physics. Links no gRPC or protobuf, so it cannot include them. Its HDF5 files
# (snapshots written and read, the initial-conditions loader) are compiled once per HDF5 library: gsph_core with the
# serial one, gsph_core_parallel_hdf5 (the MPI worker's) with the parallel one; everything else
# once, as the object library gsph_core_objects.
file(GLOB_RECURSE GSPH_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
set(GSPH_CORE_HDF5_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/io/snapshot.cpp
                           ${CMAKE_CURRENT_SOURCE_DIR}/src/io/snapshot_read.cpp
                           ${CMAKE_CURRENT_SOURCE_DIR}/src/scenes/initial_conditions.cpp)
list(REMOVE_ITEM GSPH_CORE_SOURCES ${GSPH_CORE_HDF5_SOURCES})
# Highway's foreach_target re-includes the SIMD sources by their path under src/. No contraction
# into FMA there: each lane keeps the scalar code's roundings (simd/godunov_pair_lanes.hpp), the
# same on every instruction set.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/simd/godunov_pair_lanes.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/simd/solid_rate_lanes.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/simd/solid_acceleration_lanes.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/simd/kernel_value_lanes.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/simd/fluid_gather_lanes.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/simd/density_lanes.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/simd/pair_selection_lanes.cpp
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
# The pair loops of the solid passes: GCC's default limits leave the 3-D products Q_i phi (3 x 9
# by 9) as calls, two per pair; inlined, they do the same arithmetic without the calls (GCC's
# parameters: clang, which builds the fuzzers, does not know them).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/passes/solid_accelerations.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/passes/solid_rates.cpp
  PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:--param=max-inline-insns-single=2000>;$<$<CXX_COMPILER_ID:GNU>:--param=max-inline-insns-auto=2000>")

function(gsph_core_target name kind)
  add_library(${name} ${kind} ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE spdlog::spdlog hwy::hwy)
  # No contraction into FMA anywhere in core: the kernel's exp (kernel/portable_exp.hpp) and the
  # lanes rely on separately rounded products, whatever -march a build adds.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O3> -ffp-contract=off)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
gsph_core_target(gsph_core_objects OBJECT ${GSPH_CORE_SOURCES})
gsph_core_target(gsph_core STATIC $<TARGET_OBJECTS:gsph_core_objects> ${GSPH_CORE_HDF5_SOURCES})
target_link_libraries(gsph_core PRIVATE hdf5::hdf5)
if(GSPH_PARALLEL_HDF5)
  gsph_core_target(gsph_core_parallel_hdf5 STATIC $<TARGET_OBJECTS:gsph_core_objects> ${GSPH_CORE_HDF5_SOURCES})
  target_link_libraries(gsph_core_parallel_hdf5 PUBLIC PkgConfig::GSPH_HDF5_PARALLEL)
endif()

if(GSPH_MPI)
  add_subdirectory(mpi)
endif()
