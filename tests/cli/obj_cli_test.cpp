// pips render FILE.obj and pips info FILE.obj: an OBJ mesh framed and lit without a camera or
// lights, its statistics, and one-line errors with the file and line; an OBJ placed twice by an
// .iv scene's File node, its triangles where the transforms put them.

#include <cmath>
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

namespace {

// The 2 x 2 square of kSquare twice, from a camera 10 above z = 0 looking down -z: moved to
// x = -2, and (through a USE) scaled by 2 in x, turned a quarter about z and moved to (2, 0, 1),
// where it covers x 1..3, y -2..2.
const char* kTwice = R"(#Inventor V2.1 ascii
PerspectiveCamera { position 0 0 10 }
PointLight { location 0 0 10 }
Separator {
  Translation { translation -2 0 0 }
  DEF square File { name "mesh/square.obj" }
}
Separator {
  Transform { translation 2 0 1 rotation 0 0 1 1.5707963 scaleFactor 2 1 1 }
  USE square
}
)";

/// What the ray through the centre of pixel (x, y) of a w x h image from kTwice's camera hits:
/// its distance along the camera's axis (the depth AOV), 0 for nothing, -1 within 1e-3 of an
/// edge (not checked).
float expected_depth(int x, int y, int w, int h) {
    const double half_h = std::tan(0.5 * 0.785398), half_w = half_h * w / h;
    const double sx = ((x + 0.5) * 2.0 / w - 1.0) * half_w,
                 sy = (1.0 - (y + 0.5) * 2.0 / h) * half_h;
    struct Square {
        double z, x0, x1, y0, y1;
    };
    // Nearer first: the turned copy at z = 1, then the moved one at z = 0.
    for (const Square& q : {Square{1, 1, 3, -2, 2}, Square{0, -3, -1, -1, 1}}) {
        const double t = 10.0 - q.z, px = sx * t, py = sy * t;
        const double inside =
            std::fmin(std::fmin(px - q.x0, q.x1 - px), std::fmin(py - q.y0, q.y1 - py));
        if (std::fabs(inside) < 1e-3) return -1.0f;
        if (inside > 0) return float(t);
    }
    return 0.0f;
}

} // namespace

TEST_CASE("an .iv scene places an OBJ twice with File and USE: info counts, depths where "
          "expected",
          "[cli][obj][iv]") {
    const fs::path here = dir("file-node");
    fs::create_directories(here / "mesh");
    write(here, "mesh/square.obj", kSquare);
    write(here, "mesh/square.mtl", kSquareMtl);
    write(here, "twice.iv", kTwice);
    const auto info = pips::test::run_pips(here, "info twice.iv");
    INFO(info.err);
    REQUIRE(info.code == 0);
    CHECK(info.err.empty());
    CHECK(info.out.find("nodes       File 1, PerspectiveCamera 1, PointLight 1, Separator 2, "
                        "Transform 1, Translation 1; USE 1\n") != std::string::npos);
    CHECK(info.out.find("meshes      2: 4 triangles, 8 vertices; 0 with normals, 0 with "
                        "texture coordinates\n") != std::string::npos);
    CHECK(info.out.find("materials   1;") != std::string::npos); // square.mtl's red, once
    CHECK(info.out.find("bounds      (-3, -2, 0) - (3, 2, 1)\n") != std::string::npos);

    fs::remove(here / "twice.exr");
    const auto r = pips::test::run_pips(
        here, "render twice.iv -W 64 -H 48 --spp-max 1 --aov depth --aov albedo -q -o twice.exr");
    INFO(r.err);
    REQUIRE(r.code == 0);
    const pips::Image image = pips::read_image((here / "twice.exr").string());
    pips::test::require_finite(image);
    const std::vector<float>* depth = nullptr;
    const std::vector<float>* albedo_red = nullptr;
    for (const pips::Image::Channel& c : image.channels) {
        if (c.name == "depth") depth = &c.values;
        if (c.name == "albedo.R") albedo_red = &c.values;
    }
    REQUIRE(depth);
    REQUIRE(albedo_red);
    int near_copy = 0, far_copy = 0, background = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const float want = expected_depth(x, y, image.width, image.height);
            if (want < 0) continue;
            const std::size_t i = std::size_t(y) * std::size_t(image.width) + std::size_t(x);
            INFO("pixel " << x << ", " << y);
            CHECK((*depth)[i] == Approx(want).margin(1e-4));
            CHECK((*albedo_red)[i] == Approx(want > 0 ? 0.9f : 0.0f).margin(1e-3));
            near_copy += want == 9.0f, far_copy += want == 10.0f, background += want == 0.0f;
        }
    // Both copies seen whole: 2 x 4 units at distance 9 (a pixel is 2 tan(22.5 deg) 9 / 48 =
    // 0.155 units there: about 330 pixels) and 2 x 2 at 10 (about 134).
    CHECK(near_copy > 300);
    CHECK(far_copy > 120);
    CHECK(background > 2500);
}

TEST_CASE("an .iv scene whose File names a missing or malformed OBJ: one line, exit 1",
          "[cli][obj][iv]") {
    const fs::path here = dir("file-errors");
    write(here, "missing.iv", "#Inventor V2.1 ascii\nFile { name \"gone.obj\" }\n");
    write(here, "bad.iv", "#Inventor V2.1 ascii\nSeparator { File { name \"bad.obj\" } }\n");
    write(here, "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n");
    for (const char* command : {"info", "render"}) {
        const std::string tail = std::string(command) == "render" ? " -W 8 -H 6 -q -o out.png" : "";
        const auto missing =
            pips::test::run_pips(here, std::string(command) + " missing.iv" + tail);
        CHECK(missing.code == 1);
        CHECK(missing.err == "pips: missing.iv:2:13: File name 'gone.obj': cannot read 'gone.obj': "
                             "No such file or directory\n");
        const auto bad = pips::test::run_pips(here, std::string(command) + " bad.iv" + tail);
        CHECK(bad.code == 1);
        CHECK(bad.err == "pips: bad.obj:4:7: face corner '99999999999999999999': vertex index "
                         "99999999999999999999 is out of range: the file has 3 vertices (1..3) "
                         "(in the OBJ file the File at bad.iv:2:13 reads)\n");
    }
    CHECK_FALSE(fs::exists(here / "out.png"));
}
