#pragma once
// Checking output paths before any work is done, so a typo or a folder we cannot write into
// costs no render.

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include "cli/numbers.h"
#include "cli/ranks.h"
#include "core/error.h"

namespace pips::cli {

/// Why no file can be created in `dir` ("" when one can): a probe file is made and removed,
/// since permission bits alone do not tell (root ignores them; /proc refuses everyone).
inline std::string cannot_write_into(const std::filesystem::path& dir) {
    std::string probe = ((dir.empty() ? std::filesystem::path(".") : dir) / ".pips-probe-XXXXXX");
    const int fd = ::mkstemp(probe.data());
    if (fd < 0) return std::strerror(errno);
    ::close(fd);
    ::unlink(probe.c_str());
    return {};
}

/// Why `path` is no name a file system takes ("" when it is): a part longer than NAME_MAX or a
/// whole longer than PATH_MAX.
inline std::string name_problem(const std::string& path) {
    if (path.empty()) return "must not be empty";
    if (path.size() >= PATH_MAX)
        return "path of " + std::to_string(path.size()) + " characters is too long";
    for (const auto& part : std::filesystem::path(path))
        if (part.native().size() > NAME_MAX)
            return "name " + shown(part.native()) + " is too long (over " +
                   std::to_string(NAME_MAX) + " bytes)";
    return {};
}

/// Why `path` cannot be written as an output file ("" when it can): its folder must exist and
/// take new files, and the path itself must not be a folder.
inline std::string output_file_problem(const std::string& path) {
    if (const std::string why = name_problem(path); !why.empty()) return why;
    // Under mpirun only rank 0 writes: the others' file systems need not have the folder.
    if (launcher_rank() != 0) return {};
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) return shown(path) + " is a folder";
    const auto dir = std::filesystem::path(path).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
        return "output directory " + shown(dir.string()) + " does not exist";
    if (const std::string why = cannot_write_into(dir); !why.empty())
        return "cannot write into " + shown(dir.empty() ? "." : dir.string()) + ": " + why;
    return {};
}

/// Why `dir` cannot be an output folder ("" when it can): it must be a folder that takes new
/// files, or not exist yet below one that does (the command creates it).
inline std::string output_folder_problem(const std::string& dir) {
    if (const std::string why = name_problem(dir); !why.empty()) return why;
    if (launcher_rank() != 0) return {};
    std::error_code ec;
    std::filesystem::path existing = dir;
    while (!existing.empty() && !std::filesystem::exists(existing, ec))
        existing = existing.parent_path();
    if (existing.empty()) existing = ".";
    if (!std::filesystem::is_directory(existing, ec))
        return shown(existing.string()) + " is not a folder";
    if (const std::string why = cannot_write_into(existing); !why.empty())
        return "cannot write into " + shown(existing.string()) + ": " + why;
    return {};
}

/// An output folder that output_folder_problem accepts.
inline CLI::Validator output_folder_validator() {
    return CLI::Validator([](std::string& dir) { return output_folder_problem(dir); }, "DIR");
}

/// Accepts paths ending in .png, .exr or .ppm (any case) that output_file_problem accepts.
inline CLI::Validator output_path_validator() {
    return CLI::Validator(
        [](std::string& path) -> std::string {
            std::string ext = std::filesystem::path(path).extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(),
                           [](unsigned char c) { return char(std::tolower(c)); });
            if (ext != ".png" && ext != ".exr" && ext != ".ppm")
                return "output " + shown(path) + " must end in .png, .exr or .ppm";
            return output_file_problem(path);
        },
        "FILE");
}

/// Any output file (a JSON report, an .iv scene) that output_file_problem accepts.
inline CLI::Validator output_file_validator() {
    return CLI::Validator([](std::string& path) { return output_file_problem(path); }, "FILE");
}

/// Creates `dir` (and its parents) when missing; throws pips::Error when that fails or when no
/// file can be made in it. For commands that write a folder of files: before the first one.
inline void make_output_folder(const std::string& dir) {
    if (dir.empty()) throw Error("the output folder must not be empty");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir, ec))
        throw Error(shown(dir) + ": cannot create the output folder" +
                    (ec ? ": " + ec.message() : std::string()));
    if (const std::string why = cannot_write_into(dir); !why.empty())
        throw Error(shown(dir) + ": cannot write into the output folder: " + why);
}

} // namespace pips::cli
