// pips render FILE.obj and pips info FILE.obj: an OBJ mesh framed and lit without a camera or
// lights, its statistics, and one-line errors with the file and line.

#include <filesystem>
#include <fstream>
#include <string>

#include "core/image/image_io.h"
#include "tests/support/finite_image.h"
#include "tests/support/run_pips.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;
using pips::test::line_count;

namespace {

/// Each test case its own folder: CTest runs them in parallel.
fs::path dir(const std::string& test_case) {
    return pips::test::scratch_dir("cli_obj/" + test_case);
}

void write(const fs::path& dir, const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
}

// A red square facing +z (the default view looks down -z at it), with a material file.
const char* kSquare = "mtllib square.mtl\nusemtl red\n"
                      "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n";
const char* kSquareMtl = "newmtl red\nKd 0.9 0.1 0.1\nKs 0 0 0\n";

} // namespace

TEST_CASE("pips info reads an OBJ mesh and its materials", "[cli][obj]") {
    const fs::path here = dir("info");
    write(here, "square.obj", kSquare);
    write(here, "square.mtl", kSquareMtl);
    const auto r = pips::test::run_pips(here, "info square.obj");
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(r.err.empty());
    CHECK(r.out.find("statements  f 1, mtllib 1, v 4\n") != std::string::npos);
    CHECK(r.out.find("meshes      1: 2 triangles, 4 vertices;") != std::string::npos);
    CHECK(r.out.find("materials   1;") != std::string::npos);
    CHECK(r.out.find("camera      none in the file") != std::string::npos);
    CHECK(r.out.find("bounds      (-1, -1, 0) - (1, 1, 0)") != std::string::npos);
}

TEST_CASE("pips render frames an OBJ mesh and lights it with a headlight", "[cli][obj]") {
    const fs::path here = dir("render");
    write(here, "square.obj", kSquare);
    write(here, "square.mtl", kSquareMtl);
    fs::remove(here / "square.exr");
    const auto r =
        pips::test::run_pips(here, "render square.obj -W 32 -H 24 --spp-max 4 -q -o square.exr");
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(r.err.find("warning: no lights: a headlight at the camera") != std::string::npos);
    const pips::Image image = pips::read_image((here / "square.exr").string());
    pips::test::require_finite(image);
    REQUIRE(image.width == 32);
    // The centre is the square, lit head on: red from Kd, over the default grey ambient term.
    const float* centre = image.pixel(16, 12);
    CHECK(centre[0] > 0.5f);
    CHECK(centre[1] < 0.5f * centre[0]);
}

TEST_CASE("a malformed OBJ file is one line naming the file and line, exit 1", "[cli][obj]") {
    const fs::path here = dir("errors");
    write(here, "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n# a comment\nf 1 2 7\n");
    for (const char* command : {"info bad.obj", "render bad.obj -W 8 -H 6 -q -o bad.png"}) {
        const auto r = pips::test::run_pips(here, command);
        INFO(command << ": " << r.err);
        CHECK(r.code == 1);
        CHECK(line_count(r.err) == 1);
        CHECK(r.err == "pips: bad.obj:5:7: face corner '7': vertex index 7 is out of range: the "
                       "file has 3 vertices (1..3)\n");
    }
    CHECK_FALSE(fs::exists(here / "bad.png"));
}

