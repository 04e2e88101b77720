#pragma once
// Checking output paths before any work is done, so a typo costs no render.

#include <algorithm>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/ranks.h"

namespace pips::cli {

/// Accepts paths ending in .png, .exr or .ppm (any case) whose directory exists.
inline CLI::Validator output_path_validator() {
    return CLI::Validator(
        [](std::string& path) -> std::string {
            std::string ext = std::filesystem::path(path).extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(),
                           [](unsigned char c) { return char(std::tolower(c)); });
            if (ext != ".png" && ext != ".exr" && ext != ".ppm")
                return "output '" + path + "' must end in .png, .exr or .ppm";
            const auto dir = std::filesystem::path(path).parent_path();
            // Under mpirun only rank 0 writes: the others' file systems need not have the folder.
            if (!dir.empty() && launcher_rank() == 0 && !std::filesystem::is_directory(dir))
                return "output directory '" + dir.string() + "' does not exist";
            return {};
        },
        "FILE");
}

} // namespace pips::cli
