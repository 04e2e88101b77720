#pragma once
// A scene file with every file it reads (its .csg, its texture images) as bytes, for the ranks
// of an MPI job that cannot read them from a shared file system (pips render
// --broadcast-scene): rank 0 reads them, the job broadcasts them, every other rank loads the
// scene from memory.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scene/description.h"
#include "scene/diagnostics.h"

namespace pips::scene {

struct SceneFiles {
    std::string iv_path, iv_text;
    std::string csg_path;                ///< the .csg beside the scene (read or not)
    std::optional<std::string> csg_text; ///< when there is one
    /// Texture files as the scene's maps name them (resolved paths), with their bytes; a file
    /// that cannot be read is left out (compile_scene then reports it or, with
    /// missing_textures_warn, renders without it).
    std::vector<std::pair<std::string, std::string>> textures;
};

/// Reads the scene (as load_scene, warnings to warn) and the files it names; the Description goes
/// to `scene` when given. Throws pips::Error as load_scene does.
SceneFiles read_scene_files(const std::filesystem::path& iv_path, const WarningSink& warn = {},
                            Description* scene = nullptr);

/// One byte string of the files, and back; unpack throws pips::Error on a malformed one.
std::string pack_scene_files(const SceneFiles& files);
SceneFiles unpack_scene_files(const std::string& bytes);

/// The scene from the files' bytes (as load_scene would read it from the files), with each
/// texture written into texture_dir (which must exist) and its maps pointing there.
Description load_scene_files(const SceneFiles& files, const std::filesystem::path& texture_dir,
                             const WarningSink& warn = {});

} // namespace pips::scene
