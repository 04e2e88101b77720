// The File node of .iv scenes: an OBJ mesh placed under the transform in effect, with its .mtl
// materials or else the Material in effect, read once per path, and one-line errors that name
// the OBJ file (and, for errors inside it, the File that read it).

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <sys/stat.h>

#include "scene/compile.h"
#include "scene/load.h"
#include "tests/support/run_pips.h"
#include "tests/support/scene_text.h"

#include "catch2/catch.hpp"

using namespace pips;
namespace fs = std::filesystem;
using pips::test::error_of;

namespace {

/// Each test case its own folder: CTest runs them in parallel.
fs::path folder(const std::string& test_case) {
    return test::scratch_dir("file_node/" + test_case);
}

fs::path write(const std::string& test_case, const std::string& name, const std::string& text) {
    return test::write_file(folder(test_case), name, text);
}

// Two groups: a triangle in z = -1 without a material, and a red triangle in z = 0 with a
// normal and texture coordinates (material 'red' of tri.mtl).
const char* kTriObj = R"(mtllib tri.mtl
v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 -1
v 1 0 -1
v 0 1 -1
vt 0 0
vt 1 0
vt 0 1
vn 1 1 0
g plain
f 4 5 6
g red
usemtl red
f 1/1/1 2/2/1 3/3/1
)";
const char* kTriMtl = "newmtl red\nKd 1 0 0\nKa 1 1 1\n";

// The OBJ twice: scaled by 2 in x and moved to x = 10, with a texture transform; turned a
// quarter about z. A blue Material is in effect for the faces without an .mtl material.
const char* kTwice = R"(#Inventor V2.1 ascii
Material { diffuseColor 0 0 1 }
Separator {
  Translation { translation 10 0 0 }
  Scale { scaleFactor 2 1 1 }
  Texture2Transform { translation 0.5 0 }
  File { name "tri.obj" }
}
DEF turned Separator {
  Rotation { rotation 0 0 1 1.5707963 }
  File { name "sub/../tri.obj" }
}
)";

bool near(const Vec3& a, const Vec3& b, float tolerance = 1e-6f) {
    return std::fabs(a.x - b.x) <= tolerance && std::fabs(a.y - b.y) <= tolerance &&
           std::fabs(a.z - b.z) <= tolerance;
}

Hit trace_down(const World& w, float x, float y, float z) {
    return w.geometry.intersect1(
        Ray{{x, y, z}, {0, 0, -1}, 0.0f, std::numeric_limits<float>::infinity()});
}

} // namespace

TEST_CASE("File places an OBJ's meshes under the transform in effect, each time it is met",
          "[scene][iv][obj]") {
    write("twice", "tri.obj", kTriObj);
    write("twice", "tri.mtl", kTriMtl);
    fs::create_directories(folder("twice") / "sub");
    const scene::Description d = scene::load_scene(write("twice", "twice.iv", kTwice));
    REQUIRE(d.meshes.size() == 4); // two groups, twice
    CHECK(d.triangle_count() == 4);
    CHECK(d.stats.nodes.at("File") == 2);

    // The first placement: x' = 10 + 2 x.
    const scene::Mesh& red = d.meshes[1];
    REQUIRE(red.positions.size() == 3);
    CHECK(near(red.positions[0], {10, 0, 0}));
    CHECK(near(red.positions[1], {12, 0, 0}));
    CHECK(near(red.positions[2], {10, 1, 0}));
    CHECK(red.pos.line == 7); // the File node in the .iv file
    CHECK(red.name.empty());
    // Normals by the inverse transpose: (1, 1, 0) under a scale of 2 in x is along (1/2, 1, 0).
    REQUIRE(red.normals.size() == 1);
    CHECK(near(red.normals[0], Vec3{0.5f, 1, 0} / std::sqrt(1.25f)));
    // Texture coordinates through the Texture2Transform.
    REQUIRE(red.texcoords.size() == 3);
    CHECK(red.texcoords[red.texcoord_indices[0][1]].x == 1.5f);
    CHECK(near(d.meshes[0].positions[0], {10, 0, -1}));

    // The second: a quarter turn about z, (x, y) -> (-y, x); under the DEF name of its group.
    const scene::Mesh& turned = d.meshes[3];
    CHECK(near(turned.positions[1], {0, 1, 0}));
    CHECK(near(turned.positions[2], {-1, 0, 0}));
    CHECK(near(turned.normals[0], Vec3{-1, 1, 0} / std::sqrt(2.0f)));
    CHECK(turned.name == "turned");

    // Materials: 'red' from the .mtl file, read once for both placements (the two names are one
    // path), with Ka 1 1 1 as 0.2; the group without one takes the blue Material in effect.
    const scene::Material& m0 = d.materials[red.triangle_materials[0]];
    CHECK(m0.name == "red");
    CHECK(m0.diffuse.x == 1.0f);
    CHECK(m0.ambient.x == Approx(0.2f));
    CHECK(turned.triangle_materials[0] == red.triangle_materials[0]);
    const scene::Material& plain = d.materials[d.meshes[0].triangle_materials[0]];
    CHECK(plain.diffuse.z == 1.0f);
    CHECK(plain.diffuse.x == 0.0f);
    CHECK(d.materials[d.meshes[2].triangle_materials[0]].name == "turned");
    CHECK(d.materials.size() == 3); // red, and the Material under each of two names
}

TEST_CASE("rays hit a twice-placed OBJ where its transforms put it", "[scene][iv][obj]") {
    write("hits", "tri.obj", kTriObj);
    write("hits", "tri.mtl", kTriMtl);
    fs::create_directories(folder("hits") / "sub");
    const World w = scene::compile_scene(scene::load_scene(write("hits", "twice.iv", kTwice)));
    REQUIRE(w.triangle_material.size() == 4);
    // Over the scaled copy: its red triangle at z = 0, then the plain one at z = -1.
    const Hit top = trace_down(w, 11.0f, 0.25f, 5.0f);
    REQUIRE(top.prim >= 0);
    CHECK(top.t == Approx(5.0f));
    CHECK(w.materials[std::size_t(w.triangle_material[std::size_t(top.prim)])].diffuse.x == 1.0f);
    const Hit below = trace_down(w, 11.0f, 0.25f, -0.5f);
    REQUIRE(below.prim >= 0);
    CHECK(below.t == Approx(0.5f));
    CHECK(w.materials[std::size_t(w.triangle_material[std::size_t(below.prim)])].diffuse.z == 1.0f);
    // x = 11.5 is inside the scaled triangle only (x' <= 12 - 2 y').
    CHECK(trace_down(w, 11.5f, 0.2f, 5.0f).prim >= 0);
    CHECK(trace_down(w, 10.5f, 0.9f, 5.0f).prim < 0);
    // The turned copy lies in x <= 0: hit at (-0.25, 0.25), nothing at (0.25, 0.25), where the
    // OBJ's own coordinates would have put it.
    const Hit turned = trace_down(w, -0.25f, 0.25f, 3.0f);
    REQUIRE(turned.prim >= 0);
    CHECK(turned.t == Approx(3.0f));
    CHECK(trace_down(w, 0.25f, 0.25f, 3.0f).prim < 0);
}

TEST_CASE("File errors name the OBJ file: no name, not an OBJ, missing, unreadable, malformed",
          "[scene][iv][obj]") {
    const fs::path here = folder("errors");
    auto error = [&](const std::string& body) {
        const fs::path iv = write("errors", "e.iv", test::kIvHeader + body);
        return error_of([&] { scene::load_scene(iv); });
    };
    const std::string iv = (here / "e.iv").string();
    CHECK(error("File {}\n") == iv + ":2:1: File needs a name: the Wavefront OBJ file to read, as "
                                     "in File { name \"mesh.obj\" } (relative to the scene's "
                                     "folder)");
    CHECK(error("File { name \"\" }\n").find(":2:1: File needs a name") != std::string::npos);
    CHECK(error("Separator {\n  File { name \"other.iv\" }\n}\n") ==
          iv + ":3:15: File name 'other.iv' is not a Wavefront OBJ file: File reads .obj meshes "
               "only");
    const std::string missing = (here / "missing.obj").string();
    CHECK(error("File { name \"missing.obj\" }\n") ==
          iv + ":2:13: File name 'missing.obj': cannot read '" + missing +
              "': No such file or directory");
    fs::create_directories(here / "folder.obj");
    CHECK(error("File { name \"folder.obj\" }\n") ==
          iv + ":2:13: File name 'folder.obj': cannot read '" + (here / "folder.obj").string() +
              "': it is a directory");
    const fs::path fifo = here / "fifo.obj";
    fs::remove(fifo);
    REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
    CHECK(error("File { name \"fifo.obj\" }\n") ==
          iv + ":2:13: File name 'fifo.obj': cannot read '" + fifo.string() +
              "': not a regular file");
    // An error inside the OBJ file is at its own line and column, and says which File read it.
    const fs::path bad = write("errors", "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    CHECK(error("Separator {\n  File { name \"bad.obj\" }\n}\n") ==
          bad.string() +
              ":4:7: face corner '9': vertex index 9 is out of range: the file has 3 "
              "vertices (1..3) (in the OBJ file the File at " +
              iv + ":3:3 reads)");
    write("errors", "empty.obj", "");
    CHECK(error("File { name \"empty.obj\" }\n") ==
          (here / "empty.obj").string() +
              ": no faces (an OBJ mesh needs 'f' lines) (in the OBJ "
              "file the File at " +
              iv + ":2:1 reads)");
    // Shape rules: an area light is a face set; a transform must be invertible.
    write("errors", "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    CHECK(error("DEF lamp_arealight File { name \"tri.obj\" }\n")
              .find(":2:1: flag 'arealight' of 'lamp_arealight' on a File: an area light is a "
                    "FaceSet or IndexedFaceSet") != std::string::npos);
    CHECK(error("Scale { scaleFactor 0 1 1 }\nFile { name \"tri.obj\" }\n")
              .find(":3:1: File is under a singular transform") != std::string::npos);
}

TEST_CASE("File's triangles count against the scene's limit, each time it is placed",
          "[scene][iv][obj]") {
    write("limit", "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 2\n");
    const fs::path iv =
        write("limit", "limit.iv",
              std::string(test::kIvHeader) + "DEF t File { name \"tri.obj\" }\nUSE t\nUSE t\n");
    scene::ReadLimits limits;
    limits.max_triangles = 5;
    CHECK(error_of([&] { scene::load_scene(iv, {}, {}, limits); }) ==
          iv.string() + ":2:1: with the 2 triangles of " + (folder("limit") / "tri.obj").string() +
              " the scene passes its limit of 5 triangles (is a big mesh USEd many times?)");
    limits.max_triangles = 6;
    CHECK(scene::load_scene(iv, {}, {}, limits).triangle_count() == 6);
}

TEST_CASE("a File's name flags: useCSG makes its mesh an operand; material flags where they "
          "apply",
          "[scene][iv][obj]") {
    write("flags", "cube.obj",
          "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n"
          "f 2 3 4\n");
    write("flags", "cube.csg", "both = - body_useCSG ball_useCSG\n");
    const scene::Description d = scene::load_scene(
        write("flags", "cube.iv",
              std::string(test::kIvHeader) + "DEF body_useCSG File { name \"cube.obj\" }\n" +
                  "DEF ball_useCSG Sphere { radius 0.2 }\n"));
    REQUIRE(d.meshes.size() == 1);
    CHECK(d.meshes[0].csg_operand);
    REQUIRE(d.csg_trees.size() == 1);
    CHECK(d.csg_trees[0].nodes[1].operand.kind == scene::ShapeRef::Kind::mesh);

    // Flags reach the faces that take the Material in effect; on an OBJ whose faces all have
    // .mtl materials they can do nothing, which is a warning.
    write("flags", "red.obj", "mtllib red.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write("flags", "red.mtl", "newmtl red\nKd 1 0 0\n");
    write("flags", "grey.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    std::vector<scene::Warning> warnings;
    const scene::Description f = scene::load_scene(
        write("flags", "glass.iv",
              std::string(test::kIvHeader) + "DEF a_ior1p3 File { name \"grey.obj\" }\n" +
                  "DEF b_ior1p3 File { name \"red.obj\" }\nTexture2 { filename \"t.png\" }\n" +
                  "DEF c_difftex File { name \"grey.obj\" }\n"),
        {}, [&](const scene::Warning& w) { warnings.push_back(w); });
    REQUIRE(f.meshes.size() == 3);
    CHECK(f.materials[f.meshes[0].triangle_materials[0]].index_of_refraction == Approx(1.3f));
    // red.mtl's material as written: no Ni, which tinyobjloader reads as 1; not the flag's 1.3.
    CHECK(f.materials[f.meshes[1].triangle_materials[0]].index_of_refraction == 1.0f);
    CHECK(fs::path(f.materials[f.meshes[2].triangle_materials[0]].map(scene::MapSlot::diffuse).path)
              .filename() == "t.png");
    REQUIRE(warnings.size() == 2);
    CHECK(warnings[0].pos.line == 3);
    CHECK(warnings[0].message.find("the material flags of 'b_ior1p3' have no effect here: every "
                                   "face of ") == 0);
    CHECK(warnings[1].pos.line == 5);
    CHECK(warnings[1].message.find("need texture coordinates") != std::string::npos);
}

TEST_CASE("OBJ warnings reach the .iv reader's sink under the OBJ file's name",
          "[scene][iv][obj]") {
    write("warnings", "nomtl.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    std::vector<scene::Warning> warnings;
    const scene::Description d = scene::load_scene(
        write("warnings", "w.iv", std::string(test::kIvHeader) + "File { name \"nomtl.obj\" }\n"),
        {}, [&](const scene::Warning& w) { warnings.push_back(w); });
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0].file == (folder("warnings") / "nomtl.obj").string());
    CHECK(warnings[0].message.find("gone.mtl") != std::string::npos);
    CHECK(d.stats.warnings == 1);
}
