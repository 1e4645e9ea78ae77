# gsph_core_tests: every test of core/, mirroring its folders.
file(GLOB_RECURSE GSPH_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gsph_core_tests ${GSPH_CORE_TEST_SOURCES})
target_link_libraries(gsph_core_tests PRIVATE gsph_core GTest::gtest GTest::gtest_main hdf5::hdf5)
target_include_directories(gsph_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gsph_add_labelled_tests(gsph_core_tests)
