#pragma once
// From what a scene file says (scene::Description) to what the renderer traces (World): the
// meshes and shapes with their materials, the lights, the camera.

#include "core/world.h"
#include "scene/description.h"

namespace pips::scene {

/// Flattens the description into a World and builds its BVH. What the renderer cannot show yet
/// is reported through `warn` (once per kind, at the first place it occurs) and approximated or
/// left out: texture maps (ignored). CSG trees are one primitive each, a closed operand mesh
/// (ShapeHints SOLID) a solid and an open one a surface. An area light is also two emissive
/// triangles, so camera rays see it. Without a camera the view is
/// Inventor's viewAll: along -z at the whole scene, 45 degrees high; without lights, a headlight
/// at the camera (as Inventor's viewers add). Throws pips::Error for an empty scene (nothing to
/// render).
World compile_scene(const Description& d, const WarningSink& warn = {},
                    bvh::BuildReport* report = nullptr);

} // namespace pips::scene
