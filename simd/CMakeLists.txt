# The packet vocabulary: header-only, on xsimd.
add_library(pips_simd INTERFACE)
target_include_directories(pips_simd INTERFACE ${PROJECT_SOURCE_DIR})
# Debian's xsimd target links "xtl", a library xsimd does not need and libxsimd-dev does not
# pull in; the headers are all pips uses.
target_include_directories(pips_simd SYSTEM INTERFACE ${xsimd_INCLUDE_DIRS})
target_link_libraries(pips_simd INTERFACE pips_flags)
