# Offline programs built on core alone.

# Linear stability analyser: table, omega^2(k), auto rule, confirmation runs (docs/stability.md).
find_package(CLI11 CONFIG QUIET)
add_executable(gsph-stability gsph_stability.cpp)
target_link_libraries(gsph-stability PRIVATE gsph_core)
if(CLI11_FOUND)
  target_link_libraries(gsph-stability PRIVATE CLI11::CLI11)
endif()
