# gsph_server_tests: job store, job manager, and the gRPC service end to end (in-process server on
# 127.0.0.1, ephemeral port). Core's HDF5 snapshots and checkpoints are tested in tests/core/io.
file(GLOB GSPH_SERVER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gsph_server_tests ${GSPH_SERVER_TEST_SOURCES})
target_link_libraries(gsph_server_tests PRIVATE gsph_server_lib GTest::gtest GTest::gtest_main hdf5::hdf5)
target_include_directories(gsph_server_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gsph_add_labelled_tests(gsph_server_tests)
