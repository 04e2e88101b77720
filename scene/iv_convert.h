#pragma once
// The meaning of an Inventor node graph: a traversal that carries Inventor's state (matrix,
// material, bindings, coordinates, normals, texture coordinates, textures, shape hints, the
// current DEF name) and turns shapes, lights and the camera into a scene::Description.
// Semantics follow the Open Inventor 2.1 reference (SoSeparator, SoTransform, ...); docs/
// scene-format.md lists each rule and simplification.

#include <filesystem>
#include <string>
#include <string_view>

#include "scene/description.h"
#include "scene/iv_nodes.h"
#include "scene/read_limits.h"

namespace pips::scene {

/// Builds the Description of a parsed file. Texture file names are resolved against
/// `scene_dir` (the folder of the .iv file). Throws pips::Error for bad values (a zero
/// rotation axis, a negative radius, a singular transform), out-of-range indices and the
/// limits; the Description is returned whole or not at all.
Description convert_iv(const IvFile& file, const std::filesystem::path& scene_dir,
                       const ReadLimits& limits = {}, const WarningSink& warn = {});

/// parse_iv and convert_iv in one call.
Description read_iv(std::string_view text, const std::string& file,
                    const std::filesystem::path& scene_dir, const ReadLimits& limits = {},
                    const WarningSink& warn = {});

/// Inventor's SoTransform matrix, T * C * R * SO * S * SO^-1 * C^-1 (column vectors: the right
/// factor applies first), from its field values.
Affine transform_matrix(const Vec3& translation, const Vec3& rotation_axis, float rotation_angle,
                        const Vec3& scale_factor, const Vec3& scale_axis, float scale_angle,
                        const Vec3& center);

/// An SoMatrixTransform matrix, written row by row for row vectors (v' = v M), as the Affine
/// of column vectors; false when its last column is not (0, 0, 0, w != 0) (projective).
bool affine_from_inventor_matrix(const float m[16], Affine& out);

} // namespace pips::scene
