# gsph: the command-line client. gsph_client_lib holds everything but main, for the tests.
find_package(CLI11 CONFIG REQUIRED)
file(GLOB GSPH_CLIENT_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_library(gsph_client_lib STATIC connection.cpp cli.cpp ${GSPH_CLIENT_COMMANDS})
target_include_directories(gsph_client_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gsph_client_lib PUBLIC gsph_proto CLI11::CLI11)

add_executable(gsph main.cpp)
target_link_libraries(gsph PRIVATE gsph_client_lib)
