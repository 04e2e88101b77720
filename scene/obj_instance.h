#pragma once
// An OBJ mesh placed in an .iv scene by a File node (scene/iv_convert.cpp): the meshes of the OBJ
// file's Description moved to world space under the transform in effect, with their materials
// renumbered into the scene's. docs/scene-format.md, "OBJ meshes in an .iv scene".

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "scene/description.h"

namespace pips::scene {

/// Where a File node puts an OBJ file's meshes.
struct ObjPlacement {
    std::string file; ///< the .iv file, and the File node in it, for errors
    SourcePos pos;
    Affine object_to_world; ///< finite, non-singular (checked by the caller)
    TexTransform texture_matrix;
    /// The scene material of each material of the OBJ's Description.
    std::span<const std::uint32_t> materials;
};

/// Appends the OBJ's meshes to `out` in world space: positions by object_to_world, normals by
/// its inverse transpose made unit length, texture coordinates by texture_matrix, each
/// triangle's material through `materials`. Names, CSG flags and SourcePos are the caller's to
/// set. Throws pips::Error at the File node for a point or normal that overflows in world space.
void place_obj(const Description& obj, const ObjPlacement& where, std::vector<Mesh>& out);

} // namespace pips::scene
