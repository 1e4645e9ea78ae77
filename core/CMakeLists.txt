# gsph_core: all physics. Links no gRPC or protobuf, so it cannot include them.
file(GLOB_RECURSE GSPH_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gsph_core STATIC ${GSPH_CORE_SOURCES})
target_include_directories(gsph_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gsph_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE hdf5::hdf5 spdlog::spdlog hwy::hwy)
# Highway's foreach_target re-includes the SIMD sources by their path under src/. No contraction
# into FMA there: each lane keeps the scalar code's roundings (simd/godunov_pair_lanes.hpp).
target_include_directories(gsph_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/simd/godunov_pair_lanes.cpp
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_compile_options(gsph_core PRIVATE $<$<CONFIG:Release>:-O3>)
set_target_properties(gsph_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(GSPH_MPI)
  add_subdirectory(mpi)
endif()
