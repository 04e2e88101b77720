#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/io/atomic_file.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;

namespace {

// A fresh, empty directory per test case: CTest runs test cases in parallel processes, and the
// checks below look at everything in the directory.
fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::path(PIPS_TEST_TMP) / "atomic_file" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void put(const fs::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    REQUIRE(out.good());
}

std::string get(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in.good());
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
    return names;
}

const char old_raw[] = "old contents\0\x01\xff with a NUL and high bytes\n";
const std::string old_contents(old_raw, sizeof old_raw - 1);

} // namespace

TEST_CASE("write_atomically: replaces the file on success", "[atomic_file]") {
    const fs::path dir = fresh_dir("success");
    const std::string path = (dir / "out.txt").string();
    put(path, old_contents);
    std::string seen_temp;
    pips::write_atomically(path, [&](const std::string& temp) {
        seen_temp = temp;
        // An empty file of our own, next to the target.
        CHECK(fs::exists(temp));
        CHECK(fs::file_size(temp) == 0);
        put(temp, "new contents");
        CHECK(get(path) == old_contents); // untouched until the callback returns
    });
    CHECK(get(path) == "new contents");
    CHECK(fs::path(seen_temp).parent_path() == dir);
    CHECK(seen_temp.rfind(path + ".tmp.", 0) == 0);
    CHECK_FALSE(fs::exists(seen_temp));
    CHECK(entries(dir) == std::vector<std::string>{"out.txt"});
}

TEST_CASE("write_atomically: creates a missing file", "[atomic_file]") {
    const fs::path dir = fresh_dir("create");
    const std::string path = (dir / "new.bin").string();
    pips::write_atomically(path,
                           [](const std::string& temp) { put(temp, std::string(1000, 'x')); });
    CHECK(get(path) == std::string(1000, 'x'));
    CHECK(entries(dir) == std::vector<std::string>{"new.bin"});
}

TEST_CASE("write_atomically: a throwing callback leaves the old file and no temp file",
          "[atomic_file]") {
    const fs::path dir = fresh_dir("failure");
    const std::string path = (dir / "out.txt").string();
    put(path, old_contents);

    SECTION("std::runtime_error propagates unchanged") {
        CHECK_THROWS_MATCHES(pips::write_atomically(path,
                                                    [](const std::string& temp) {
                                                        put(temp, "half writ");
                                                        throw std::runtime_error("boom");
                                                    }),
                             std::runtime_error, Catch::Message("boom"));
    }
    SECTION("pips::Error propagates unchanged") {
        CHECK_THROWS_MATCHES(pips::write_atomically(
                                 path, [](const std::string&) { throw pips::Error("bad thing"); }),
                             pips::Error, Catch::Message("bad thing"));
    }
    CHECK(get(path) == old_contents);
    CHECK(entries(dir) == std::vector<std::string>{"out.txt"});
}

TEST_CASE("write_atomically: a missing directory is a pips::Error naming the path",
          "[atomic_file]") {
    const fs::path dir = fresh_dir("missing_dir");
    const std::string path = (dir / "no" / "such" / "out.txt").string();
    bool called = false;
    CHECK_THROWS_MATCHES(pips::write_atomically(path, [&](const std::string&) { called = true; }),
                         pips::Error,
                         Catch::Message("cannot write '" + path + "': No such file or directory"));
    CHECK_FALSE(called);
    CHECK(entries(dir).empty());
}

TEST_CASE("write_atomically: every write gets its own temporary file", "[atomic_file]") {
    const fs::path dir = fresh_dir("unique");
    const std::string path = (dir / "out.txt").string();
    std::string first, second;
    pips::write_atomically(path, [&](const std::string& temp) {
        first = temp;
        // A nested write to the same target must not collide with the outer one.
        pips::write_atomically(path, [&](const std::string& inner) {
            second = inner;
            put(inner, "inner");
        });
        put(temp, "outer");
    });
    CHECK(first != second);
    CHECK(get(path) == "outer");
    CHECK(entries(dir) == std::vector<std::string>{"out.txt"});
}
