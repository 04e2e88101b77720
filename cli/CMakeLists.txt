file(GLOB PIPS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pips ${PIPS_CLI_SOURCES})
target_link_libraries(pips PRIVATE pips_scene CLI11::CLI11)
