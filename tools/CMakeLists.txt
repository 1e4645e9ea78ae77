# Offline programs built on core alone.

# Long runs of the sound wave and plate scenes for docs/elastic.md (tools/figures/).
add_executable(gsph_elastic_runs figures/elastic_runs.cpp)
target_link_libraries(gsph_elastic_runs PRIVATE gsph_core)

# Linear stability analyser: table, omega^2(k), auto rule, confirmation runs (docs/stability.md).
find_package(CLI11 CONFIG QUIET)
add_executable(gsph-stability gsph_stability.cpp)
target_link_libraries(gsph-stability PRIVATE gsph_core)
if(CLI11_FOUND)
  target_link_libraries(gsph-stability PRIVATE CLI11::CLI11)
endif()
