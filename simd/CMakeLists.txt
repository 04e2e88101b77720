# The packet vocabulary: header-only, on xsimd.
add_library(pips_simd INTERFACE)
set_target_properties(pips_simd PROPERTIES EXPORT_NAME simd)
# pips's headers name each other from the project root ("core/...", "simd/..."); the public
# umbrella headers are <pips/pips.h> and <pips/scene.h> (include/). Installed, the same tree
# sits under include/pips/ (cmake/install.cmake).
target_include_directories(pips_simd INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include> $<INSTALL_INTERFACE:include/pips>)
# Debian's xsimd target links "xtl", a library xsimd does not need and libxsimd-dev does not
# pull in; the headers are all pips uses. (The installed package adds them in pipsConfig.cmake.)
target_include_directories(pips_simd SYSTEM INTERFACE $<BUILD_INTERFACE:${xsimd_INCLUDE_DIRS}>)
target_link_libraries(pips_simd INTERFACE pips_flags)
