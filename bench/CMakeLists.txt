# Google Benchmark programs.
add_executable(gsph_force_bench force_bench.cpp)
target_link_libraries(gsph_force_bench PRIVATE gsph_core benchmark::benchmark)

# Speed-against-accuracy study (docs/speed_accuracy.md); tests/bench may have added it already.
if(NOT TARGET gsph_study)
  add_subdirectory(study)
endif()
