# The subcommands as a library (pips_cli), so that tests can list every option from the parser
# itself (tests/cli/cli_fuzz_test.cpp); the executable is main.cpp and the allocation functions
# of core/io/allocation_functions.cpp.
file(GLOB PIPS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER PIPS_CLI_SOURCES EXCLUDE REGEX "/cli/main\\.cpp$")
add_library(pips_cli STATIC ${PIPS_CLI_SOURCES})
target_link_libraries(pips_cli PUBLIC pips_scene CLI11::CLI11)
if(PIPS_MPI)
  target_link_libraries(pips_cli PRIVATE pips_mpi)
endif()
add_executable(pips main.cpp)
target_link_libraries(pips PRIVATE pips_cli pips_allocation)
