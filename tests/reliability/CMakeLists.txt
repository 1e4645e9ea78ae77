# gsph_reliability_tests: gsphd as a separate process on 127.0.0.1 (ephemeral port) under load,
# kill -9, data-directory faults, vanishing clients, NaN jobs, TLS, tokens, crafted ids, limits.
# Suites *Integration* are CI-sized (label integration), *Slow* the full runs (label slow); the
# sizes of the slow runs can be changed with environment variables (docs/guarantees.md).
find_package(SQLite3 REQUIRED)
file(GLOB GSPH_RELIABILITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gsph_reliability_tests ${GSPH_RELIABILITY_SOURCES})
target_link_libraries(gsph_reliability_tests PRIVATE gsph_server_lib gsph_proto gRPC::grpc++ SQLite::SQLite3
                                                     hdf5::hdf5 GTest::gtest GTest::gtest_main)
target_include_directories(gsph_reliability_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gsph_reliability_tests PRIVATE GSPHD_PATH="$<TARGET_FILE:gsphd>"
                                                          GSPH_CLI_PATH="$<TARGET_FILE:gsph>")
add_dependencies(gsph_reliability_tests gsphd gsph)
add_test(NAME gsph_reliability_tests.integration COMMAND gsph_reliability_tests --gtest_filter=*Integration*)
set_tests_properties(gsph_reliability_tests.integration PROPERTIES LABELS integration TIMEOUT 300)
add_test(NAME gsph_reliability_tests.slow COMMAND gsph_reliability_tests --gtest_filter=*Slow*)
set_tests_properties(gsph_reliability_tests.slow PROPERTIES LABELS slow TIMEOUT 3600)
