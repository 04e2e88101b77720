file(GLOB_RECURSE PIPS_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pips_scene STATIC ${PIPS_SCENE_SOURCES})
set_target_properties(pips_scene PROPERTIES EXPORT_NAME scene)
target_link_libraries(pips_scene PUBLIC pips_core)
# Wavefront OBJ meshes (scene/obj_file.cpp): Debian's libtinyobjloader-dev, the float build.
target_link_libraries(pips_scene PRIVATE tinyobjloader::tinyobjloader)
