# Google Benchmark programs.
add_executable(gsph_force_bench force_bench.cpp)
target_link_libraries(gsph_force_bench PRIVATE gsph_core benchmark::benchmark)
