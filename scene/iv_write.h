#pragma once
// Writing a scene::Description back out as Inventor ASCII (.iv) plus its .csg trees, so that
// scene::load_scene reads an equivalent Description. The generators (card, die) and
// `pips cardgen` use it; the layout of what is written is in docs/generators.md.
//
// What round-trips exactly (bit for bit): positions, triangles, texture coordinates, shape
// transforms (as MatrixTransform), sizes and parts, materials and their name flags, texture
// paths (relative to the .iv's folder), light colours and positions, the camera's position,
// angles and distances, CSG trees. Unit vectors (mesh normals, light and camera directions)
// come back exactly when they are fixed points of the reader's normalisation v / |v|, which
// scene::stable_unit() gives; otherwise within an ulp. Area light edges come back as the
// difference of the written vertices, (corner + edge) - corner: exact when that sum is exact.
//
// What the format cannot say is an error (pips::Error naming the object), not a silent change:
// triangles of one mesh (or parts of one shape) whose materials differ in name flags or
// textures (one DEF name and one set of Texture2 nodes serve the whole face set); a
// reflectivity that is neither the specular colour nor grey; an ior outside [1, 10]; a
// shininess map that decals, a bump map that modulates or an opacity map; a texture transform
// with rotation or shear; a useCSG operand no tree uses. Not kept (equivalent, not identical):
// material sharing (each mesh or shape gets its own copies), SourcePos, ReadStats, and names,
// which gain the flags their data needs and lose the ones it contradicts, and are made unique
// among CSG operands.

#include <filesystem>
#include <string>

#include "scene/description.h"

namespace pips::scene {

struct IvText {
    std::string iv;  ///< the Inventor file
    std::string csg; ///< the .csg file; empty when the scene has no CSG trees
};

/// The scene as text. Texture paths are written relative to `iv_dir` (both taken as relative to
/// the current directory when not absolute) when iv_dir is given, else as they are.
IvText write_iv(const Description& d, const std::filesystem::path& iv_dir = {});

/// The .csg file load_scene looks for beside `iv_path`: same stem, extension .csg.
std::filesystem::path csg_path_for(const std::filesystem::path& iv_path);

/// Writes the scene to `iv_path` and, when it has CSG trees, csg_path_for(iv_path), each
/// through a temporary file renamed into place. When there are no trees but a .csg file lies
/// beside the scene, it is replaced by an empty one (a comment), so that load_scene does not
/// read stale trees. Throws pips::Error for what the format cannot say or a failed write.
void save_scene(const Description& d, const std::filesystem::path& iv_path);

/// A number for the ior and refl name flags: the fewest decimals that read back as `v`, with
/// 'p' for the point ("1p5"). v must be finite and not negative.
std::string name_flag_number(float v);

/// v / |v| repeated until it no longer changes (at most a few steps): a unit vector the reader's
/// normalisation leaves exactly as it is. Generators use it for normals and directions.
Vec3 stable_unit(const Vec3& v);

/// A camera up vector the reader keeps as it is: made perpendicular to the unit `forward` and
/// unit, repeated until that no longer changes it (the reader does it once on reading).
Vec3 stable_up(const Vec3& forward, const Vec3& up);

/// An area light edge that comes back exactly: the file holds corner + edge, the reader takes
/// the difference; a fixed point of e -> (corner + e) - corner.
Vec3 stable_edge(const Vec3& corner, const Vec3& edge);

} // namespace pips::scene
