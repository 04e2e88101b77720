#pragma once
// Reading a scene from disk: the .iv file, then the .csg file named for it or beside it.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "scene/description.h"
#include "scene/read_limits.h"

namespace pips::scene {

/// Reads `iv_path` and builds its Description; a path ending in .obj is read as a Wavefront OBJ
/// mesh instead (scene/obj_file.h), which takes no csg_path. The CSG trees come from `csg_path`
/// when given (it must exist), else from the file of the same stem with extension .csg beside the
/// scene when there is one. Warnings go to `warn`. Throws pips::Error, naming the file (and line
/// and column), for anything unreadable or malformed; there is no partial result.
Description load_scene(const std::filesystem::path& iv_path,
                       const std::optional<std::filesystem::path>& csg_path = {},
                       const WarningSink& warn = {}, const ReadLimits& limits = {});

/// load_scene from the files' bytes: iv_text is the scene file's, csg_text (when given) that of
/// the .csg file at csg_path. Names, folders and errors as load_scene with those paths.
Description load_scene_text(const std::filesystem::path& iv_path, std::string_view iv_text,
                            const std::filesystem::path& csg_path,
                            const std::optional<std::string>& csg_text,
                            const WarningSink& warn = {}, const ReadLimits& limits = {});

/// The whole file as bytes; throws pips::Error("cannot read 'PATH': REASON").
std::string read_file_bytes(const std::filesystem::path& path);

} // namespace pips::scene
