# The distributed run (label mpi): the decomposition's unit tests, and runs of gsph-mpi-worker on
# 2 and 3 ranks compared bit for bit with `gsphd run` (bit_identity.sh, mpirun.sh).
add_executable(gsph_mpi_tests decomposition_test.cpp)
target_link_libraries(gsph_mpi_tests PRIVATE gsph_mpi GTest::gtest_main)
add_test(NAME gsph_mpi_tests.unit COMMAND gsph_mpi_tests)
set_tests_properties(gsph_mpi_tests.unit PROPERTIES LABELS "unit;mpi")

if(GSPH_BUILD_SERVICE)
  find_program(GSPH_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  set(bit ${CMAKE_CURRENT_SOURCE_DIR}/bit_identity.sh)
  set(plate "{\"scene\":\"plate\",\"dimension\":2,\"sceneParameters\":{\"n_thickness\":6},\"scheme\":{\"method\":\"godunov\",\"interpolation\":\"auto\"},\"tEnd\":0.0013}")
  set(strip "{\"scene\":\"plate\",\"dimension\":3,\"sceneParameters\":{\"n_thickness\":4},\"scheme\":{\"method\":\"godunov\",\"interpolation\":\"auto\"},\"tEnd\":0.0019}")
  # Standard SPH under tension clumps (tensile instability): particles move several spacings and
  # cross the cuts; kappa = 2 keeps the halo short of covering the other rank's particles.
  set(lattice "{\"scene\":\"perturbed_lattice\",\"dimension\":3,\"sceneParameters\":{\"n\":24,\"displacement\":0.1},\"scheme\":{\"method\":\"standard\",\"kappa\":2,\"allowUnstable\":true},\"tEnd\":5}")
  # How multi-rank files are written (parallel HDF5 where the build has it); every case checks it.
  if(GSPH_PARALLEL_HDF5)
    set(output parallel)
  else()
    set(output gathered)
  endif()
  function(gsph_mpi_run name spec ranks)
    add_test(NAME mpi.${name}.${ranks}ranks
             COMMAND bash ${bit} ${CMAKE_BINARY_DIR} ${MPIEXEC_EXECUTABLE} ${name}_${ranks} ${spec} ${ranks}
                     --output ${output} ${ARGN})
    set_tests_properties(mpi.${name}.${ranks}ranks PROPERTIES LABELS mpi TIMEOUT 300 RUN_SERIAL TRUE)
  endfunction()
  gsph_mpi_run(plate2d_n6 "${plate}" 2 --max-halo 0.95)
  gsph_mpi_run(plate2d_n6 "${plate}" 3)
  # The gathered files (rank 0 writes), forced where parallel HDF5 is built: the same bits.
  add_test(NAME mpi.plate2d_n6_gathered.2ranks
           COMMAND bash ${bit} ${CMAKE_BINARY_DIR} ${MPIEXEC_EXECUTABLE} plate2d_n6_gathered_2 ${plate} 2
                   --output gathered -- --gathered-output)
  set_tests_properties(mpi.plate2d_n6_gathered.2ranks PROPERTIES LABELS mpi TIMEOUT 300 RUN_SERIAL TRUE)
  gsph_mpi_run(strip3d_n4 "${strip}" 2 --max-halo 0.95)
  gsph_mpi_run(lattice3d_crossing "${lattice}" 2 --min-migrated 1 --max-halo 0.95)
  # Stopped with a checkpoint on 2 ranks after the first output, finished on 3 and on 1.
  set(plate_out "{\"scene\":\"plate\",\"dimension\":2,\"sceneParameters\":{\"n_thickness\":6},\"scheme\":{\"method\":\"godunov\",\"interpolation\":\"auto\"},\"tEnd\":0.0013,\"outputInterval\":0.0005}")
  gsph_mpi_run(plate2d_n6_resume_on_3 "${plate_out}" 2 --resume-on 3 1)
  gsph_mpi_run(plate2d_n6_resume_on_1 "${plate_out}" 2 --resume-on 1 1)
  # Solids on the per-pass halo (one cut-off; the rates' L, Q, S, rhoEvolved of the halo from their
  # owners): the deep halo gives the same bits, and its code with one cut-off must differ (the
  # solid's chained passes). Second-order states (the halo's grad ln rho and L), standard SPH with
  # its clamp at rest, and the plate at n = 8 on 8 ranks, whose cuts pass through the clamp ghosts'
  # stencils (without the ranks' clamp zone, docs/scaling.md, it differs from one process).
  gsph_mpi_run(plate2d_n6_deep "${plate}" 2 -- --deep-halo)
  gsph_mpi_run(plate2d_n6_shallow_halo "${plate}" 2 --expect-difference -- --deep-halo --halo-depth 1)
  set(plate2 "{\"scene\":\"plate\",\"dimension\":2,\"sceneParameters\":{\"n_thickness\":6},\"scheme\":{\"method\":\"godunov\",\"interpolation\":\"auto\",\"reconstruction\":\"second\"},\"tEnd\":0.0013}")
  gsph_mpi_run(plate2d_n6_second "${plate2}" 3)
  set(plateStd "{\"scene\":\"plate\",\"dimension\":2,\"sceneParameters\":{\"n_thickness\":6},\"scheme\":{\"method\":\"standard\"},\"tEnd\":0.0013}")
  gsph_mpi_run(plate2d_n6_standard "${plateStd}" 3)
  set(plate8 "{\"scene\":\"plate\",\"dimension\":2,\"sceneParameters\":{\"n_thickness\":8},\"scheme\":{\"method\":\"godunov\",\"interpolation\":\"auto\"},\"tEnd\":0.0008}")
  gsph_mpi_run(plate2d_n8_clamp_cuts "${plate8}" 8)
  # Load balance: a shock tube of densities 8 and 1 with equal masses and one h, so a particle on
  # the left has 8 times the neighbours. Balanced by particle count, every rank but the last lies
  # on the left, and the busiest does 8 / (8 x 8/9 + 1 x 1/9) = 72/65 = 1.108 of the mean pair work;
  # balanced by the measured work, 1 within a cell plane and the pairs across the cuts (about 35 of
  # the 6700 particles of a rank each, docs/scaling.md "Load balance"). Both are the same bits as
  # one process.
  set(tube "{\"scene\":\"riemann_problem\",\"dimension\":1,\"sceneParameters\":{\"rho_l\":8,\"rho_r\":1,\"n\":20000},\"scheme\":{\"method\":\"godunov\",\"interpolation\":\"auto\"},\"tEnd\":0.0002}")
  gsph_mpi_run(shock_tube_work_balance "${tube}" 3 --pair-imbalance 1.0 1.01)
  gsph_mpi_run(shock_tube_particle_balance "${tube}" 2 --pair-imbalance 1.09 1.13 -- --balance particles)
  # A checkpoint of the work-balanced tube on 2 ranks finished on 3 (the re-bisection after the
  # first evaluation, then the restart's state by global index): the uninterrupted run's bits.
  set(tube_out "{\"scene\":\"riemann_problem\",\"dimension\":1,\"sceneParameters\":{\"rho_l\":8,\"rho_r\":1,\"n\":20000},\"scheme\":{\"method\":\"godunov\",\"interpolation\":\"auto\"},\"tEnd\":0.0006,\"outputInterval\":0.0002}")
  gsph_mpi_run(shock_tube_resume_on_3 "${tube_out}" 2 --resume-on 3 1)
  # A fluid with a continuity density (an initial_conditions file written by h5py), particles
  # crossing the cuts: the same bits on 2 and 3 ranks; the deep halo's code with one cut-off differs.
  set(cfluid ${CMAKE_CURRENT_SOURCE_DIR}/continuity_fluid.sh)
  add_test(NAME mpi.continuity_fluid.2ranks
           COMMAND bash ${cfluid} ${CMAKE_BINARY_DIR} ${MPIEXEC_EXECUTABLE} 2 --output ${output} --min-migrated 1)
  add_test(NAME mpi.continuity_fluid.3ranks COMMAND bash ${cfluid} ${CMAKE_BINARY_DIR} ${MPIEXEC_EXECUTABLE} 3 --output ${output})
  add_test(NAME mpi.continuity_fluid_shallow_deep.2ranks
           COMMAND bash ${cfluid} ${CMAKE_BINARY_DIR} ${MPIEXEC_EXECUTABLE} 2 --output ${output} --expect-difference
                   -- --deep-halo --halo-depth 1)
  set_tests_properties(mpi.continuity_fluid_shallow_deep.2ranks PROPERTIES ENVIRONMENT NAME_SUFFIX=_shallow_deep)
  set_tests_properties(mpi.continuity_fluid.2ranks mpi.continuity_fluid.3ranks mpi.continuity_fluid_shallow_deep.2ranks
                       PROPERTIES LABELS mpi TIMEOUT 300 RUN_SERIAL TRUE)
  # A Godunov fluid (cubic V at P0 < 0, so grad V of the halo is read) with first-order states and
  # the per-pass halo of one cut-off: the same bits on 2 and 3 ranks; the deep halo's code with one
  # cut-off must differ. The same with second-order states (the default), whose velocity gradient
  # the per-pass refresh also brings.
  set(glattice "{\"scene\":\"perturbed_lattice\",\"dimension\":2,\"sceneParameters\":{\"n\":64,\"displacement\":0.05},\"scheme\":{\"method\":\"godunov\",\"interpolation\":\"auto\",\"reconstruction\":\"first\"},\"tEnd\":3}")
  gsph_mpi_run(lattice2d_godunov "${glattice}" 2 --max-halo 0.6)
  gsph_mpi_run(lattice2d_godunov "${glattice}" 3)
  gsph_mpi_run(lattice2d_godunov_shallow_deep "${glattice}" 2 --expect-difference -- --deep-halo --halo-depth 1)
  set(glattice2 "{\"scene\":\"perturbed_lattice\",\"dimension\":2,\"sceneParameters\":{\"n\":64,\"displacement\":0.05},\"scheme\":{\"method\":\"godunov\",\"interpolation\":\"auto\",\"reconstruction\":\"second\"},\"tEnd\":3}")
  gsph_mpi_run(lattice2d_godunov_second "${glattice2}" 2 --max-halo 0.6)
  gsph_mpi_run(lattice2d_godunov_second "${glattice2}" 3)
  gsph_mpi_run(lattice2d_godunov_second_shallow_deep "${glattice2}" 2 --expect-difference -- --deep-halo --halo-depth 1)
  # JobSpec.ranks through gsphd: bit identity, a restart, a killed rank and its resume, the run
  # health against one process, stop_on_instability, cancel, refusals.
  foreach(case identity interrupt health unstable cancel refuse)
    add_test(NAME mpi.service.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/service_ranks.sh ${CMAKE_BINARY_DIR} ${MPIEXEC_EXECUTABLE} ${case})
    set_tests_properties(mpi.service.${case} PROPERTIES LABELS mpi TIMEOUT 180 RUN_SERIAL TRUE)
  endforeach()
endif()
