# One GoogleTest binary per top-level folder; ctest labels unit / integration / slow select
# tests by suite name: suites named *Slow* are slow, *Integration* are integration, the rest unit.
function(gsph_add_labelled_tests target)
  add_test(NAME ${target}.unit COMMAND ${target} --gtest_filter=-*Slow*:*Integration*)
  set_tests_properties(${target}.unit PROPERTIES LABELS unit)
  add_test(NAME ${target}.integration COMMAND ${target} --gtest_filter=*Integration*-*Slow*)
  set_tests_properties(${target}.integration PROPERTIES LABELS integration)
  add_test(NAME ${target}.slow COMMAND ${target} --gtest_filter=*Slow*)
  set_tests_properties(${target}.slow PROPERTIES LABELS slow)
endfunction()

add_subdirectory(core)
if(GSPH_BUILD_SERVICE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()
if(GSPH_BUILD_SERVICE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/client/CMakeLists.txt)
  add_subdirectory(client)
endif()
