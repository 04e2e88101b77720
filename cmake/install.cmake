# What `cmake --install` puts under the prefix, and the CMake package that finds it again.
#
#   bin/pips                              the command line
#   lib/libpips_core.a, libpips_scene.a   the libraries, as pips::core and pips::scene
#   include/pips/pips.h, scene.h          the public umbrella headers (docs/api.md)
#   include/pips/{simd,core,scene}/...    the headers those include, and nothing else
#   lib/cmake/pips/                       pipsConfig.cmake, its version file and targets
#
# Only the headers that the umbrellas reach are installed; the rest of the tree (BVH builder,
# kernels, shading internals, readers, CLI) is internal. tests/install/ builds every installed
# header on its own against an installed prefix, so a header missing from this list fails
# scripts/test.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PIPS_PUBLIC_HEADERS
  # <pips/pips.h>: the BVH over the caller's primitives and its traversal kernels (stable).
  simd/arith.h simd/mask.h simd/memory.h simd/simd.h simd/vec3v.h simd/width.h
  core/error.h
  core/math/aabb.h core/math/affine.h core/math/ray.h core/math/triangle_input.h core/math/vec3.h
  core/bvh/build_report.h core/bvh/config.h core/bvh/stats.h
  core/geometry/csg.h core/geometry/geometry.h core/geometry/hit.h core/geometry/mesh_input.h
  core/geometry/ray_stream.h core/geometry/shape_span.h core/geometry/shapes.h
  core/io/large_pages.h
  # <pips/scene.h>: scene files in, images out (provided, not yet stable).
  core/image/image.h core/image/image_io.h
  core/render/adaptive.h core/render/camera.h core/render/render.h core/render/wavefront.h
  core/shading/material.h core/shading/material_maps.h core/shading/surface.h
  core/shading/texture.h core/world.h
  scene/compile.h scene/description.h scene/diagnostics.h scene/load.h scene/read_limits.h)
foreach(header IN LISTS PIPS_PUBLIC_HEADERS)
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/${header}
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pips/${dir} COMPONENT devel)
endforeach()
install(FILES include/pips/pips.h include/pips/scene.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pips COMPONENT devel)

install(TARGETS pips RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS pips_flags pips_simd pips_core pips_scene EXPORT pipsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(PIPS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pips)
install(EXPORT pipsTargets NAMESPACE pips:: DESTINATION ${PIPS_CMAKE_DIR} COMPONENT devel)

# The ISA the libraries were built for: a program built against them must use the same packet
# width W, so pipsConfig.cmake names it (pips_MARCH) and pips::flags carries it.
if(PIPS_NATIVE)
  set(PIPS_PACKAGE_MARCH native)
else()
  set(PIPS_PACKAGE_MARCH ${PIPS_MARCH})
endif()
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/pipsConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pipsConfig.cmake INSTALL_DESTINATION ${PIPS_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
# 0.x: a minor version may change the API (docs/api.md says what is stable).
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pipsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pipsConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pipsConfigVersion.cmake
  DESTINATION ${PIPS_CMAKE_DIR} COMPONENT devel)
