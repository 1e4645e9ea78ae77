# Google Benchmark programs.
add_executable(gsph_force_bench force_bench.cpp)
target_link_libraries(gsph_force_bench PRIVATE gsph_core benchmark::benchmark)

# Speed-against-accuracy study (docs/speed_accuracy.md); tests/bench may have added it already.
if(NOT TARGET gsph_study)
  add_subdirectory(study)
endif()

# Service benchmark: submit-to-running latency and streaming overhead (docs/service.md).
if(GSPH_BUILD_SERVICE)
  add_executable(gsph_service_bench service_bench.cpp)
  target_link_libraries(gsph_service_bench PRIVATE gsph_server_lib)
endif()

# Linear stability analyser: omega^2, auto rule and table timings (docs/stability.md).
add_executable(gsph_stability_bench stability_bench.cpp)
target_link_libraries(gsph_stability_bench PRIVATE gsph_core benchmark::benchmark)

# Run health sample against one step (docs/service.md, "Run health").
add_executable(gsph_health_bench health_bench.cpp)
target_link_libraries(gsph_health_bench PRIVATE gsph_core benchmark::benchmark)
