// scene/obj_file.h: OBJ meshes and their .mtl materials as a Description, the framing
// compile_scene gives them, and one-line errors with the file and line.

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/image/image_io.h"
#include "scene/compile.h"
#include "scene/load.h"
#include "scene/obj_file.h"
#include "tests/support/obj_text.h"
#include "tests/support/run_pips.h"
#include "tests/support/scene_text.h"

#include "catch2/catch.hpp"

using namespace pips;
namespace fs = std::filesystem;
using pips::test::error_of;

namespace {

/// Each test case its own folder: CTest runs them in parallel.
fs::path folder(const std::string& test_case) {
    return test::scratch_dir("obj_file/" + test_case);
}

fs::path write(const std::string& test_case, const std::string& name, const std::string& text) {
    return test::write_file(folder(test_case), name, text);
}

// A unit quad in z = 0 (one 4-corner face, fanned into two triangles) and a triangle above it,
// in two groups, with normals, texture coordinates and two materials.
const char* kQuadObj = R"(# two groups
mtllib quad.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 0 1 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 2
g floor
usemtl red
f 1/1/1 2/2/1 3/3/1 4/4/1
g roof
usemtl shiny
f 5 6 7
)";

const char* kQuadMtl = R"(newmtl red
Kd 0.8 0.1 0.1
Ks 0 0 0
Ns 64
d 1
illum 2
map_Kd red.png
newmtl shiny
Kd 0.2 0.2 0.2
Ks 0.5 0.5 0.5
Ns 1000
d 0.25
Ni 1.33
illum 3
map_bump -bm 2 bumps.png
)";

} // namespace

TEST_CASE("OBJ groups become meshes with fanned polygons, normals and texture coordinates",
          "[scene][obj]") {
    write("groups", "quad.mtl", kQuadMtl);
    const fs::path obj = write("groups", "quad.obj", kQuadObj);
    CHECK(scene::is_obj_path(obj));
    CHECK(scene::is_obj_path("X.OBJ"));
    CHECK_FALSE(scene::is_obj_path("x.iv"));
    const scene::Description d = scene::load_scene(obj);
    REQUIRE(d.meshes.size() == 2);
    const scene::Mesh& floor = d.meshes[0];
    CHECK(floor.name == "floor");
    CHECK(floor.pos.line == 17); // its first face
    REQUIRE(floor.triangles.size() == 2);
    CHECK(floor.positions.size() == 4); // only the vertices the mesh uses
    // The fan from the first corner: (1 2 3) and (1 3 4).
    CHECK(floor.positions[floor.triangles[1][2]].y == 1.0f);
    CHECK(floor.positions[floor.triangles[1][2]].x == 0.0f);
    REQUIRE(floor.normals.size() == 1);
    CHECK(floor.normals[0].z == 1.0f); // made unit length
    REQUIRE(floor.texcoords.size() == 4);
    CHECK(floor.texcoords[floor.texcoord_indices[0][1]].x == 1.0f);
    const scene::Mesh& roof = d.meshes[1];
    CHECK(roof.normals.empty()); // no vn: flat
    CHECK(roof.texcoords.empty());
    CHECK(d.triangle_count() == 3);
    CHECK_FALSE(d.camera);
    CHECK(d.lights.empty());
    CHECK(d.stats.nodes.at("f") == 2);
    CHECK(d.stats.nodes.at("v") == 7);
    CHECK(d.stats.nodes.at("mtllib") == 1);
}

TEST_CASE("OBJ materials map Kd, Ks, Ns, d, Ni, illum, map_Kd and map_bump onto ours",
          "[scene][obj]") {
    write("materials", "quad.mtl", kQuadMtl);
    const scene::Description d = scene::load_scene(write("materials", "quad.obj", kQuadObj));
    REQUIRE(d.materials.size() == 2);
    const scene::Material& red = d.materials[d.meshes[0].triangle_materials[0]];
    CHECK(red.name == "red");
    CHECK(red.diffuse.x == Approx(0.8f));
    CHECK(red.shininess == Approx(0.5f)); // Ns 64 of 128
    CHECK(red.transparency == 0.0f);
    CHECK(red.reflectivity.x == 0.0f); // illum 2: no mirror
    const scene::TextureMap& kd = red.map(scene::MapSlot::diffuse);
    CHECK(fs::path(kd.path).filename() == "red.png");
    CHECK(fs::path(kd.path).parent_path() == folder("materials"));
    CHECK(kd.mode == scene::MapMode::modulate);
    const scene::Material& shiny = d.materials[d.meshes[1].triangle_materials[0]];
    CHECK(shiny.shininess == 1.0f); // Ns 1000, clamped
    CHECK(shiny.transparency == Approx(0.75f));
    CHECK(shiny.index_of_refraction == Approx(1.33f));
    CHECK(shiny.reflectivity.y == Approx(0.5f)); // illum 3: Ks is the mirror's weight
    CHECK(fs::path(shiny.map(scene::MapSlot::bump).path).filename() == "bumps.png");
    CHECK(shiny.bump_scale == Approx(0.02f)); // -bm 2 times the default 0.01
}

TEST_CASE("an OBJ without materials gets the default one, and a missing .mtl is a warning",
          "[scene][obj]") {
    std::vector<scene::Warning> warnings;
    const fs::path obj = write("defaults", "nomtl.obj",
                               "mtllib gone.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const scene::Description d =
        scene::load_obj(obj, [&](const scene::Warning& w) { warnings.push_back(w); });
    REQUIRE(d.materials.size() == 1);
    CHECK(d.materials[0].diffuse.x == Approx(0.8f)); // Inventor's default
    CHECK(d.meshes[0].triangle_materials[0] == 0);
    REQUIRE_FALSE(warnings.empty());
    CHECK(warnings[0].message.find("gone.mtl") != std::string::npos);
    CHECK(scene::format_warning(warnings[0]).rfind(obj.string() + ": warning: ", 0) == 0);
    // A device is not read (/dev/zero would never end): a warning too.
    warnings.clear();
    const scene::Description z =
        scene::read_obj("mtllib /dev/zero\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "zero.obj", ".",
                        [&](const scene::Warning& w) { warnings.push_back(w); });
    CHECK(z.meshes.size() == 1);
    REQUIRE_FALSE(warnings.empty());
    CHECK(warnings[0].message == "cannot read '/dev/zero': not a regular file; default materials "
                                 "used");
}

TEST_CASE("an OBJ mesh without camera or lights is framed from +z with a headlight",
          "[scene][obj]") {
    // A quad at z = -10, 4 wide: the view is along -z at it, and a ray down the middle hits it.
    const scene::Description d = scene::load_obj(
        write("framing", "far.obj", "v -2 -2 -10\nv 2 -2 -10\nv 2 2 -10\nv -2 2 -10\nf 1 2 3 4\n"));
    const World w = scene::compile_scene(d);
    CHECK(w.camera.position.z > -10.0f);
    CHECK(w.camera.forward.z == Approx(-1.0f));
    REQUIRE(w.lights.size() == 1);
    const Hit h = w.geometry.intersect1(
        Ray{w.camera.position, w.camera.forward, 0.0f, std::numeric_limits<float>::infinity()});
    CHECK(h.prim >= 0);
    CHECK(h.t == Approx(w.camera.position.z + 10.0f));
}

TEST_CASE("OBJ errors name the file and the line", "[scene][obj]") {
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    auto error = [](const std::string& name, const std::string& text) {
        const fs::path p = write("errors", name, text);
        return error_of([&] { scene::load_scene(p); }).substr(p.string().size());
    };
    CHECK(error("e1.obj", tri + "f 1 2 4\n") ==
          ":4:7: face corner '4': vertex index 4 is out of range: the file has 3 vertices (1..3)");
    CHECK(error("e2.obj", tri + "\n\nf 1 2 -4\n") ==
          ":6:7: face corner '-4': vertex index -4 is out of range: 3 vertices are written before "
          "this face (-1..-3)");
    CHECK(error("e3.obj", tri + "f 0 1 2\n") ==
          ":4:3: face corner '0': its vertex index is 0 or not a number (OBJ counts from 1, and "
          "back from -1)");
    CHECK(error("e4.obj", tri + "vn 0 0 1\nf 1//1 2//2 3//1\n") ==
          ":5:8: face corner '2//2': normal index 2 is out of range: the file has 1 normal (1..1)");
    CHECK(error("e5.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n") ==
          ":2:1: vertex 2 is not finite");
    CHECK(error("e6.obj", tri) == ": no faces (an OBJ mesh needs 'f' lines)");
    CHECK(error("e7.obj", "") == ": no faces (an OBJ mesh needs 'f' lines)");
    const fs::path missing = folder("errors") / "missing.obj";
    std::string cannot_read = "cannot read '";
    cannot_read += missing.string();
    cannot_read += "': No such file or directory";
    CHECK(error_of([&] { scene::load_scene(missing); }) == cannot_read);
    CHECK(error_of([&] {
              scene::load_scene(write("errors", "e8.obj", tri + "f 1 2 3\n"), "x.csg");
          }).find(": an OBJ mesh takes no .csg file (those are for .iv scenes)") !=
          std::string::npos);
    scene::ReadLimits limits;
    limits.max_triangles = 1;
    CHECK(error_of([&] {
              scene::load_obj(write("errors", "e9.obj", tri + "f 1 2 3\nf 3 2 1\n"), {}, limits);
          }).find("2 triangles, more than the 1 a scene may hold") != std::string::npos);
}

TEST_CASE("an OBJ face of 300 corners is fanned into 298 triangles", "[scene][obj]") {
    // tinyobjloader counts a face's corners in a byte: 300 would wrap to 44.
    const std::string text = test::obj_polygon(300, 0.02);
    const scene::Description d = scene::load_obj(write("polygon", "big.obj", text + "\n"));
    REQUIRE(d.meshes.size() == 1);
    CHECK(d.meshes[0].triangles.size() == 298);
    CHECK(d.meshes[0].triangles.back()[2] == 299);
}

TEST_CASE("an OBJ mesh read from memory names the file given and finds its .mtl in the folder",
          "[scene][obj]") {
    write("memory", "quad.mtl", kQuadMtl);
    const scene::Description d = scene::read_obj(kQuadObj, "memory.obj", folder("memory"));
    CHECK(d.source == "memory.obj");
    REQUIRE(d.materials.size() == 2);
    CHECK(d.materials[0].name == "red");
    CHECK(error_of([] { scene::read_obj("v 0 0 0\nf 1 1 2\n", "memory.obj", "nowhere"); }) ==
          "memory.obj:2:7: face corner '2': vertex index 2 is out of range: the file has 1 vertex "
          "(1..1)");
}

TEST_CASE("OBJ face indices beyond the int range, before the first vertex or 0 are errors at "
          "their corner",
          "[scene][obj]") {
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    auto error = [](const std::string& text) {
        return error_of([&] { scene::read_obj(text, "i.obj", "nowhere"); });
    };
    // tinyobjloader's atoi reads 99999999999999999999 as -1 (the last vertex) and 4294967298 as
    // 2: both would be a face of other vertices than the file says.
    CHECK(error(tri + "f 1 2 99999999999999999999\n") ==
          "i.obj:4:7: face corner '99999999999999999999': vertex index 99999999999999999999 is "
          "out of range: the file has 3 vertices (1..3)");
    CHECK(error(tri + "f 1 2 4294967298\n") ==
          "i.obj:4:7: face corner '4294967298': vertex index 4294967298 is out of range: the file "
          "has 3 vertices (1..3)");
    CHECK(error(tri + "f  1\t2 -99999999999999999999\n") ==
          "i.obj:4:8: face corner '-99999999999999999999': vertex index -99999999999999999999 is "
          "out of range: 3 vertices are written before this face (-1..-3)");
    CHECK(error(tri + "f 1 2 " + std::string(60, '9') + "\n") ==
          "i.obj:4:7: face corner '" + std::string(40, '9') + "...': vertex index " +
              std::string(21, '9') + "... is out of range: the file has 3 vertices (1..3)");
    CHECK(error(tri + "vt 0 0\nf 1/1 2/-2 3/1\n") ==
          "i.obj:5:7: face corner '2/-2': texture coordinate index -2 is out of range: 1 texture "
          "coordinate is written before this face (-1..-1)");
    // One normal back past the first would land on tinyobjloader's -1, "no normal".
    CHECK(error(tri + "vn 0 0 1\nf 1//-2 2//1 3//1\n") ==
          "i.obj:5:3: face corner '1//-2': normal index -2 is out of range: 1 normal is written "
          "before this face (-1..-1)");
    CHECK(error(tri + "f 1/1/1 2 3\n") ==
          "i.obj:4:3: face corner '1/1/1': texture coordinate index 1 is out of range: the file "
          "has no texture coordinates");
    CHECK(error(tri + "vn 0 0 1\nf 1//0 2//1 3//1\n") ==
          "i.obj:5:3: face corner '1//0': its normal index is 0 or not a number (OBJ counts from "
          "1, and back from -1)");
    CHECK(error(tri + "f 1 a 3\n") == "i.obj:4:5: face corner 'a': its vertex index is 0 or not "
                                      "a number (OBJ counts from 1, and back from -1)");
    CHECK(error("f -1 -2 -3\n" + tri) ==
          "i.obj:1:3: face corner '-1': vertex index -1 is out of range: no vertices are written "
          "before this face");
    CHECK(error("f 1 2 3\n") == "i.obj:1:3: face corner '1': vertex index 1 is out of range: "
                                "the file has no vertices");
    CHECK(error("f 1 2 5\n" + tri) == "i.obj:1:7: face corner '5': vertex index 5 is out of "
                                      "range: the file has 3 vertices (1..3)");
}

TEST_CASE("OBJ faces: relative indices, vertices written after the face, polygons fanned",
          "[scene][obj]") {
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    // Relative: -1 is the last vertex written before the face.
    const scene::Description r = scene::read_obj(tri + "v 5 5 5\nf -4 -3 -2\n", "r.obj", "nowhere");
    REQUIRE(r.meshes.size() == 1);
    CHECK(r.meshes[0].positions.size() == 3);
    CHECK(r.meshes[0].positions[r.meshes[0].triangles[0][1]].x == 1.0f);
    // Positive indices count the whole file.
    const scene::Description f = scene::read_obj("f 1 2 3\n" + tri, "f.obj", "nowhere");
    REQUIRE(f.meshes.size() == 1);
    CHECK(f.meshes[0].positions[f.meshes[0].triangles[0][2]].y == 1.0f);
    // A pentagon is three triangles from its first corner: (1 2 3) (1 3 4) (1 4 5).
    const scene::Description p =
        scene::read_obj(tri + "v 1 1 0\nv 0.5 1.5 0\nf 1 2 4 5 3\n", "p.obj", "nowhere");
    const scene::Mesh& m = p.meshes[0];
    REQUIRE(m.triangles.size() == 3);
    for (const auto& t : m.triangles) CHECK(m.positions[t[0]].x == 0.0f);
    CHECK(m.positions[m.triangles[2][2]].y == 1.0f); // corner 5 is vertex 3, (0, 1, 0)
    CHECK(m.positions[m.triangles[1][2]].y == 1.5f);
}

TEST_CASE("OBJ materials: Ka scaled by the ambient light it is authored for, map_Ka, map_d as "
          "opacity",
          "[scene][obj]") {
    write("ambient", "a.mtl",
          "newmtl lit\nKa 1 0.5 0\nKd 0.5 0.5 0.5\nd 0.8\nmap_Ka amb.exr\n"
          "map_d -clamp on alpha.exr\nnewmtl plain\nKd 1 1 1\n"
          "newmtl dark  \nKa 0 0 0\n");
    Image alpha(2, 2);
    for (float& v : alpha.rgb) v = 0.5f;
    write_image(alpha, (folder("ambient") / "alpha.exr").string());
    write_image(alpha, (folder("ambient") / "amb.exr").string());
    const scene::Description d = scene::load_obj(
        write("ambient", "a.obj",
              "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl lit\nf 1 2 3\nusemtl plain\n"
              "f 1 3 2\nusemtl dark\nf 2 1 3\n"));
    REQUIRE(d.materials.size() == 3);
    const scene::Material& lit = d.materials[0];
    CHECK(lit.ambient.x == Approx(scene::kObjAmbientLight));
    CHECK(lit.ambient.y == Approx(0.5f * scene::kObjAmbientLight));
    CHECK(lit.ambient.z == 0.0f);
    CHECK(lit.transparency == Approx(0.2f));
    const scene::TextureMap& ka = lit.map(scene::MapSlot::ambient);
    CHECK(fs::path(ka.path).filename() == "amb.exr");
    CHECK(ka.mode == scene::MapMode::modulate);
    const scene::TextureMap& map_d = lit.map(scene::MapSlot::transparency);
    CHECK(fs::path(map_d.path).filename() == "alpha.exr");
    CHECK(map_d.mode == scene::MapMode::opacity);
    CHECK(map_d.wrap_s == scene::Wrap::clamp);
    CHECK(d.materials[1].ambient.x == 0.2f); // no Ka: Inventor's default stays
    CHECK(d.materials[2].name == "dark");    // the blanks after it are not part of it
    CHECK(d.materials[2].ambient.x == 0.0f); // Ka 0 0 0 is black
    // Compiled: the opacity map reaches the renderer's material maps.
    const World w = scene::compile_scene(d);
    REQUIRE(w.material_maps.size() == 3);
    const MaterialMap& m = w.material_maps[0][TextureSlot::transparency];
    CHECK(m.texture);
    CHECK(m.opacity);
    CHECK_FALSE(m.modulate);
    CHECK(w.material_maps[0][TextureSlot::ambient].modulate);
    write("ambient", "neg.mtl", "newmtl n\nKa -1 0 0\n");
    const fs::path neg = write("ambient", "neg.obj",
                               "mtllib neg.mtl\nusemtl n\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    CHECK(error_of([&] {
              scene::load_obj(neg);
          }).find("material 'n' has a colour that is negative or not finite") != std::string::npos);
}
