file(GLOB_RECURSE PIPS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# core/mpi/ is built only with MPI (PIPS_MPI); pips_core stays free of it.
list(FILTER PIPS_CORE_SOURCES EXCLUDE REGEX "/core/mpi/")
# The executables' global operator new and delete (huge pages for large allocations): linked by
# pips and pips_bench only, not part of the library.
list(FILTER PIPS_CORE_SOURCES EXCLUDE REGEX "/core/io/allocation_functions\\.cpp$")
add_library(pips_core STATIC ${PIPS_CORE_SOURCES})
set_target_properties(pips_core PROPERTIES EXPORT_NAME core)
target_link_libraries(pips_core PUBLIC pips_simd TBB::tbb PRIVATE OpenEXR::OpenEXR PkgConfig::STB)
add_library(pips_allocation OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/io/allocation_functions.cpp)
target_link_libraries(pips_allocation PUBLIC pips_core)
if(PIPS_MPI)
  file(GLOB PIPS_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
  add_library(pips_mpi STATIC ${PIPS_MPI_SOURCES})
  target_link_libraries(pips_mpi PUBLIC pips_core MPI::MPI_CXX)
  target_compile_definitions(pips_mpi PUBLIC PIPS_HAVE_MPI=1)
endif()
