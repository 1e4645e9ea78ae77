# Speed-against-accuracy study driver (docs/speed_accuracy.md). Needs only gsph_core, so the
# CI test of its tiny preset (tests/bench) can build it without Google Benchmark.
add_executable(gsph_study study_main.cpp study_runs.cpp study_riemann.cpp)
target_link_libraries(gsph_study PRIVATE gsph_core)
target_compile_options(gsph_study PRIVATE $<$<CONFIG:Release>:-O3>)
