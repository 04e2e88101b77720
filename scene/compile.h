#pragma once
// From what a scene file says (scene::Description) to what the renderer traces (World): the
// meshes and shapes with their materials, the lights, the camera.

#include "core/world.h"
#include "scene/description.h"

namespace pips {
class TextureCache;
}

namespace pips::scene {

struct CompileOptions {
    /// A texture map whose file is missing or unreadable is left out with a warning instead of
    /// failing the scene (pips render --missing-textures=warn).
    bool missing_textures_warn = false;
    /// Where texture files are read through (shared across scenes); null: a cache of this call.
    TextureCache* textures = nullptr;
};

/// Flattens the description into a World and builds its BVH. What the renderer cannot show yet
/// is reported through `warn` (once per kind, at the first place it occurs) and approximated or
/// left out. Texture maps are read through the texture cache, each file once; a missing or
/// unreadable one throws pips::Error naming the file, the map and the material (unless
/// options.missing_textures_warn). CSG trees are one primitive each, a closed operand mesh
/// (ShapeHints SOLID) a solid and an open one a surface. An area light is also two emissive
/// triangles, so camera rays see it. Without a camera the view is
/// Inventor's viewAll: along -z at the whole scene, 45 degrees high; without lights, a headlight
/// at the camera (as Inventor's viewers add). Throws pips::Error for an empty scene (nothing to
/// render).
World compile_scene(const Description& d, const WarningSink& warn = {},
                    bvh::BuildReport* report = nullptr, const CompileOptions& options = {});

/// compile_scene up to the BVH: the primitives, materials, lights and camera build_world takes
/// (what the build benchmarks build from). Throws and warns as compile_scene does.
WorldInput compile_world_input(const Description& d, const WarningSink& warn = {},
                               const CompileOptions& options = {});

} // namespace pips::scene
