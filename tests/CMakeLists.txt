file(GLOB_RECURSE PIPS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The libFuzzer targets have their own entry point and build (PIPS_FUZZ, tests/fuzz/).
list(FILTER PIPS_TEST_SOURCES EXCLUDE REGEX "/tests/fuzz/")
# The MPI tests run under mpirun, as their own executable (below).
list(FILTER PIPS_TEST_SOURCES EXCLUDE REGEX "/tests/mpi/")
add_executable(pips_tests ${PIPS_TEST_SOURCES})
target_link_libraries(pips_tests PRIVATE pips_scene pips_cli Catch2::Catch2)
# Tests that run the pips executable or read fixtures find them through these.
target_compile_definitions(pips_tests PRIVATE
  PIPS_EXE="$<TARGET_FILE:pips>"
  PIPS_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  PIPS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(pips_tests pips)
include(Catch)
catch_discover_tests(pips_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# ---- MPI ------------------------------------------------------------------------------------
# tests/mpi/: the farms in one process per rank, under mpirun with 1, 2 and 3 ranks (3 on two
# cores needs --oversubscribe). tests/cli/mpi_cli_test.cpp runs `mpirun pips ...` as a user does.
if(PIPS_MPI)
  file(GLOB PIPS_MPI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
  add_executable(pips_mpi_tests ${PIPS_MPI_TEST_SOURCES})
  target_link_libraries(pips_mpi_tests PRIVATE pips_scene pips_mpi Catch2::Catch2)
  # Open MPI refuses to start as root unless told (CI runs as root); binding to cores off, so
  # that the ranks' TBB pools see both cores and concurrent tests do not pile onto one.
  set(PIPS_MPIRUN_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1)
  foreach(ranks 1 2 3)
    add_test(NAME mpi_farms_${ranks}_ranks
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe
        --bind-to none $<TARGET_FILE:pips_mpi_tests>)
    set_tests_properties(mpi_farms_${ranks}_ranks PROPERTIES ENVIRONMENT "${PIPS_MPIRUN_ENV}"
      TIMEOUT 300)
  endforeach()
  target_compile_definitions(pips_tests PRIVATE PIPS_MPIRUN="${MPIEXEC_EXECUTABLE}")
  # Building the tests (scripts/test builds pips_tests) builds these too: CTest runs both.
  add_dependencies(pips_tests pips_mpi_tests)
endif()
