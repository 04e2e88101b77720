file(GLOB PIPS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pips_bench ${PIPS_BENCH_SOURCES})
# bench/main.cpp is the main: Google Benchmark's, plus --mesh and --write-obj.
# The command line's allocation functions (core/io/allocation_functions.cpp), so that pips is
# measured as it runs there.
target_link_libraries(pips_bench PRIVATE pips_scene benchmark::benchmark pips_allocation)
if(embree_FOUND)
  target_link_libraries(pips_bench PRIVATE embree)
  target_compile_definitions(pips_bench PRIVATE PIPS_HAVE_EMBREE=1)
endif()

# Strong scaling across MPI ranks (bench/mpi/): its own executable, run under mpirun
# (scripts/mpi_scaling).
if(PIPS_MPI)
  add_executable(pips_bench_mpi ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_bench.cpp)
  target_link_libraries(pips_bench_mpi PRIVATE pips_scene pips_mpi benchmark::benchmark)
endif()

# pips_bench --mesh on a generated mesh (the card pile written as OBJ), with the report's table.
if(PIPS_BUILD_TESTS)
  add_test(NAME bench_mesh COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/bench/mesh_bench_test.py
    $<TARGET_FILE:pips_bench> ${CMAKE_CURRENT_BINARY_DIR}/mesh_test)
  set_tests_properties(bench_mesh PROPERTIES TIMEOUT 600)
  # pips_bench --count (scripts/kernel_counts): one checked pass of each kernel over a scene's
  # recorded rays, the count of rays printed; a ray set it does not know is one error.
  add_test(NAME bench_count COMMAND $<TARGET_FILE:pips_bench> --count twocards shadow)
  set_tests_properties(bench_count PROPERTIES PASS_REGULAR_EXPRESSION "^rays [1-9][0-9]*\n$"
    TIMEOUT 300)
  add_test(NAME bench_count_bad_rays COMMAND $<TARGET_FILE:pips_bench> --count twocards mirror)
  set_tests_properties(bench_count_bad_rays PROPERTIES
    PASS_REGULAR_EXPRESSION "rays must be camera or shadow, not 'mirror'" TIMEOUT 60)
  # The SAH settings (--traversal-cost, --max-leaf-size): a bad value is one error, exit 2.
  add_test(NAME bench_bad_leaf_size COMMAND $<TARGET_FILE:pips_bench> --max-leaf-size=256)
  set_tests_properties(bench_bad_leaf_size PROPERTIES
    PASS_REGULAR_EXPRESSION "--max-leaf-size=256: expected an integer from 1 to 255" TIMEOUT 60)
endif()

# Instruction counts of one trace pass with and without spatial splits (docs/bvh.md):
# bench/callgrind/spatial_trace.cpp, run under valgrind --tool=callgrind.
add_executable(pips_spatial_trace ${CMAKE_CURRENT_SOURCE_DIR}/callgrind/spatial_trace.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/card_pile.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ray_sets.cpp)
target_link_libraries(pips_spatial_trace PRIVATE pips_scene)
