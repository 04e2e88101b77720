#pragma once
// Wavefront OBJ meshes (and their .mtl materials) as a scene Description, read with
// tinyobjloader. What maps onto pips's materials is in docs/scene-format.md ("OBJ meshes").

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "scene/description.h"
#include "scene/read_limits.h"

namespace pips::scene {

/// The ambient light an .mtl file's Ka is taken to be authored for: a material's ambient colour
/// is kObjAmbientLight * Ka, where pips's ambient light is 1 (the seed's materials are authored
/// for it; their ambientColor defaults to 0.2). 0.2 is the default ambient light of OpenGL's
/// light model and of Inventor's SoEnvironment, which OBJ viewers shade Ka with, and it makes the
/// Ka 1 1 1 that exporters often write Inventor's default ambient colour.
inline constexpr float kObjAmbientLight = 0.2f;

/// Whether the file is read as OBJ: its extension is .obj, in any case.
bool is_obj_path(const std::filesystem::path& path);

/// Reads the OBJ file and the .mtl files its mtllib lines name (beside it) into a Description:
/// one Mesh per OBJ object or group, polygons fan-triangulated as written (counter-clockwise is
/// the front), normals and texture coordinates where every corner of a mesh has them, and
/// no camera or lights (compile_scene then frames the mesh from +z with a headlight). Faces
/// without a material get Inventor's default one. Throws pips::Error naming the file (and line,
/// where there is one) for an unreadable file, a malformed face, an index that is 0, beyond the
/// int range or outside the file's vertices (normals, texture coordinates; a relative index
/// before the first), a non-finite vertex, no faces at all, or more triangles than limits allow;
/// a missing .mtl file or an unknown material name is a warning.
Description load_obj(const std::filesystem::path& path, const WarningSink& warn = {},
                     const ReadLimits& limits = {});

/// load_obj from the file's bytes: `file` names it in errors, and the .mtl files are read from
/// `folder` (texture maps are resolved against it too).
Description read_obj(std::string_view text, const std::string& file,
                     const std::filesystem::path& folder, const WarningSink& warn = {},
                     const ReadLimits& limits = {});

/// read_obj's Description, and which of its materials (if any) is the default one it gives the
/// faces without a material of the .mtl files: the .iv reader's File node gives those faces the
/// Material in effect instead.
struct ObjContents {
    Description scene;
    std::optional<std::uint32_t> default_material; ///< into scene.materials
};

ObjContents read_obj_contents(std::string_view text, const std::string& file,
                              const std::filesystem::path& folder, const WarningSink& warn = {},
                              const ReadLimits& limits = {});

} // namespace pips::scene
