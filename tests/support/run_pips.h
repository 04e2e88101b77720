#pragma once
// Running the pips executable as a user does, from tests: exit code, stdout and stderr.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace pips::test {

struct PipsResult {
    int code;
    std::string out, err;
};

/// A scratch folder under PIPS_TEST_TMP, created on first use.
inline std::filesystem::path scratch_dir(const std::string& name) {
    const std::filesystem::path d = std::filesystem::path(PIPS_TEST_TMP) / name;
    std::filesystem::create_directories(d);
    return d;
}

/// Writes `text` to dir / name, making the folders it needs, and returns its path.
inline std::filesystem::path write_file(const std::filesystem::path& dir, const std::string& name,
                                        const std::string& text) {
    const std::filesystem::path p = dir / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

/// Runs a shell command in `dir`, capturing stdout, stderr and the exit code. The capture files
/// are per process: CTest runs test cases in parallel.
inline PipsResult run_command(const std::filesystem::path& dir, const std::string& command) {
    const std::string tag = std::to_string(::getpid());
    const std::string out = (dir / ("stdout." + tag)).string();
    const std::string err = (dir / ("stderr." + tag)).string();
    const std::string cmd =
        "cd '" + dir.string() + "' && " + command + " >'" + out + "' 2>'" + err + "'";
    const int status = std::system(cmd.c_str());
    auto slurp = [](const std::string& p) {
        std::ifstream f(p);
        std::stringstream s;
        s << f.rdbuf();
        return s.str();
    };
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

/// Runs pips in `dir` with the given arguments (a shell fragment).
inline PipsResult run_pips(const std::filesystem::path& dir, const std::string& args) {
    return run_command(dir, "'" + std::string(PIPS_EXE) + "' " + args);
}

/// Number of lines (newlines) in s.
inline int line_count(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

} // namespace pips::test
