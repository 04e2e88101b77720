file(GLOB_RECURSE PIPS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The libFuzzer targets have their own entry point and build (PIPS_FUZZ, tests/fuzz/).
list(FILTER PIPS_TEST_SOURCES EXCLUDE REGEX "/tests/fuzz/")
add_executable(pips_tests ${PIPS_TEST_SOURCES})
target_link_libraries(pips_tests PRIVATE pips_scene Catch2::Catch2)
# Tests that run the pips executable or read fixtures find them through these.
target_compile_definitions(pips_tests PRIVATE
  PIPS_EXE="$<TARGET_FILE:pips>"
  PIPS_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  PIPS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(pips_tests pips)
include(Catch)
catch_discover_tests(pips_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
