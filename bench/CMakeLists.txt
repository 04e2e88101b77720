file(GLOB PIPS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pips_bench ${PIPS_BENCH_SOURCES})
target_link_libraries(pips_bench PRIVATE pips_scene benchmark::benchmark benchmark::benchmark_main)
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
