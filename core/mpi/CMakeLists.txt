# gsph_mpi: the distributed run (domain decomposition, halo exchange, migration) over MPI. Built
# with GSPH_MPI only; gsph_core itself never needs MPI.
add_library(gsph_mpi STATIC src/cell_decomposition.cpp src/exchange.cpp src/distribute.cpp src/distributed_simulation.cpp
  src/parallel_snapshot.cpp)
target_include_directories(gsph_mpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(gsph_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
if(GSPH_PARALLEL_HDF5)  # the worker's core: snapshots through the parallel HDF5 (parallel_snapshot.cpp)
  target_link_libraries(gsph_mpi PUBLIC gsph_core_parallel_hdf5 MPI::MPI_CXX)
else()
  target_link_libraries(gsph_mpi PUBLIC gsph_core MPI::MPI_CXX PRIVATE hdf5::hdf5)
endif()
target_compile_options(gsph_mpi PRIVATE $<$<CONFIG:Release>:-O3>)
