file(GLOB_RECURSE PIPS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pips_core STATIC ${PIPS_CORE_SOURCES})
target_link_libraries(pips_core PUBLIC pips_simd TBB::tbb PRIVATE OpenEXR::OpenEXR PkgConfig::STB)
