// scene/pov_write.h: a compiled scene written for POV-Ray holds the same triangles, CSG trees,
// camera, lights and materials. Only the text is checked: POV-Ray need not be installed.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/image/image_io.h"
#include "scene/card_textures.h"
#include "scene/compile.h"
#include "scene/pov_write.h"
#include "scene/seed_scenes.h"

#include "catch2/catch.hpp"

using namespace pips;
namespace fs = std::filesystem;

namespace {

/// How often `what` occurs in `text`.
int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
        ++n;
    return n;
}

/// The counts written after each "NAME { " (e.g. face_indices), in order.
std::vector<long> list_sizes(const std::string& text, const std::string& name) {
    std::vector<long> sizes;
    const std::regex re(name + R"( \{ (\d+))");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
         ++it)
        sizes.push_back(std::stol((*it)[1].str()));
    return sizes;
}

long sum(const std::vector<long>& v) {
    long s = 0;
    for (long x : v) s += x;
    return s;
}

/// The three numbers of the first "KEY <x, y, z>".
Vec3 vector_after(const std::string& text, const std::string& key) {
    const std::regex re(key + R"( <([-0-9.e+]+), ([-0-9.e+]+), ([-0-9.e+]+)>)");
    std::smatch m;
    if (!std::regex_search(text, m, re)) return {NAN, NAN, NAN};
    return {std::stof(m[1].str()), std::stof(m[2].str()), std::stof(m[3].str())};
}

/// A small world: two meshes of two materials (one textured, one transparent), a box with a
/// sphere cut out of it, a point and an area light, a camera 30 degrees high.
WorldInput small_world() {
    WorldInput w;
    w.name = "small";
    Material matte;
    matte.diffuse = {0.5f, 0.25f, 0.125f};
    matte.ambient = {0.1f, 0.05f, 0.025f};
    matte.specular = {0.2f, 0.2f, 0.2f};
    matte.shininess = 0.5f;
    Material glass;
    glass.diffuse = {0.8f, 0.4f, 0.2f};
    glass.transparency = 0.75f;
    glass.ior = 1.5f;
    w.materials = {matte, glass, Material{}};
    // Material 0 has a 4 x 2 diffuse map.
    Image img(4, 2);
    for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = float(i % 5) / 5.0f;
    w.material_maps.resize(3);
    w.material_maps[0][TextureSlot::diffuse].texture =
        std::make_shared<const Texture>(img, TextureKind::colour);
    const auto quad = [&](float z, int m) {
        w.geometry.triangles.push_back({{0, 0, z}, {1, 0, z}, {1, 1, z}});
        w.geometry.triangles.push_back({{0, 0, z}, {1, 1, z}, {0, 1, z}});
        w.triangle_material.push_back(m), w.triangle_material.push_back(m);
        TriangleShading s;
        s.s0 = 0, s.t0 = 0, s.s1 = 1, s.t1 = 0, s.s2 = 1, s.t2 = 1;
        s.dpds = {1, 0, 0}, s.dpdt = {0, 1, 0};
        w.surfaces.triangles.push_back(s), w.surfaces.triangles.push_back(s);
    };
    quad(0, 0);
    quad(1, 0);
    quad(2, 1);
    w.geometry.triangles.push_back({{0, 0, 3}, {1, 0, 3}, {0, 1, 3}});
    w.triangle_material.push_back(1);
    w.surfaces.triangles.push_back({});
    csg::Tree t;
    const std::int32_t box = t.box({Affine::translate({5, 0, 0}), {2, 2, 2}});
    const std::int32_t ball = t.sphere({Affine::translate({5, 0, 1}), 0.75f});
    t.set_source(box, PrimKind::csg, 0);
    t.set_source(ball, PrimKind::csg, 1);
    t.subtract(box, ball);
    w.geometry.csg.push_back(std::move(t));
    w.csg_material = {2, 0};
    w.camera = Camera::look_at({0, -10, 5}, {0, 0, 0}, {0, 0, 1}, 30.0f * 0.0174532925f);
    w.lights.push_back({{3, 4, 5}, {0.5f, 0.5f, 0.5f}});
    Light area{{-1, -1, 8}, {1, 1, 1}, Light::Kind::area};
    area.edge_u = {2, 0, 0}, area.edge_v = {0, 2, 0};
    w.lights.push_back(area);
    return w;
}

} // namespace

TEST_CASE("POV-Ray export: triangles, CSG, camera, lights and materials", "[scene][pov]") {
    const WorldInput w = small_world();
    scene::PovOptions o;
    o.area_light_size = 17;
    o.area_light_adaptive = 2;
    const scene::PovScene s = scene::pov_scene(w, o);
    const std::string& text = s.text;

    // Every triangle once, in one mesh2 per material (5 of material 0 and 1 ... 4 and 3).
    const std::vector<long> faces = list_sizes(text, "face_indices");
    REQUIRE(faces.size() == 2);
    CHECK(sum(faces) == long(w.geometry.triangles.size()));
    CHECK(faces[0] == 4);
    CHECK(faces[1] == 3);
    // Shared corners are written once: the first mesh's two quads have 8 distinct corners.
    CHECK(list_sizes(text, "vertex_vectors")[0] == 8);
    CHECK(list_sizes(text, "uv_indices")[0] == 4);

    // The box minus the sphere is a difference, box first.
    CHECK(count(text, "difference {") == 1);
    CHECK(count(text, "merge {") == 0);
    const std::size_t diff = text.find("difference {");
    CHECK(text.find("box {", diff) < text.find("sphere {", diff));
    CHECK(text.find("<-1, -1, -1>, <1, 1, 1>", diff) != std::string::npos);
    CHECK(text.find("matrix <1, 0, 0, 0, 1, 0, 0, 0, 1, 5, 0, 1>", diff) != std::string::npos);

    // The camera: the image's height (up, unit) at 0.5 / tan(15 degrees), looking at the origin.
    const Vec3 d = vector_after(text, "direction");
    CHECK(length(d) == Approx(0.5 / std::tan(15.0 * 3.14159265358979 / 180.0)).epsilon(1e-6));
    CHECK(dot(normalize(d), normalize(Vec3{0, 10, -5})) == Approx(1.0).epsilon(1e-6));
    CHECK(length(vector_after(text, "up")) == Approx(1.0).epsilon(1e-6));
    CHECK(text.find("image_width / image_height") != std::string::npos);

    // The lights: the area light centred, its edges and grid, adaptive, jittered.
    CHECK(count(text, "light_source {") == 2);
    CHECK(
        text.find("<0, 0, 8>\n  color rgb <1, 1, 1>\n  area_light <2, 0, 0>, <0, 2, 0>, 17, 17") !=
        std::string::npos);
    CHECK(text.find("adaptive 2") != std::string::npos);
    CHECK(text.find("jitter") != std::string::npos);

    // Materials: the map is a texture file; the glass filters by its colour scaled to a top of
    // 1, and its diffuse factor brings back the colour's brightness; Blinn roughness 1 / 64.
    REQUIRE(s.textures.size() == 1);
    CHECK(s.textures[0].image.width == 4);
    CHECK(s.textures[0].image.height == 2);
    CHECK(text.find("image_map { png \"textures/t0.png\" gamma srgb") != std::string::npos);
    CHECK(text.find("rgbf <1, 0.5, 0.25, 0.75>") != std::string::npos);
    CHECK(text.find("diffuse 0.800000012") != std::string::npos);
    CHECK(text.find("interior { ior 1.5 }") != std::string::npos);
    CHECK(text.find("roughness 0.015625") != std::string::npos);
}

TEST_CASE("POV-Ray export of jack-die: every triangle, the dice's CSG, the textures",
          "[scene][pov][seed]") {
    const WorldInput w =
        scene::compile_world_input(scene::seed_scene("jack-die", scene::texture_dir()));
    const fs::path dir = fs::path(PIPS_TEST_TMP) / ("pov_write_" + std::to_string(getpid()));
    fs::remove_all(dir);
    const fs::path pov = scene::write_pov(w, dir, "jack-die");
    std::ifstream f(pov);
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();

    // The free triangles and those of the CSG trees' mesh and surface leaves, each once.
    long csg_triangles = 0;
    int differences = 0;
    for (const csg::Tree& t : w.geometry.csg) {
        for (const csg::Leaf& l : t.leaves()) csg_triangles += long(l.triangles.size());
        for (const csg::Node& n : t.nodes()) differences += n.op == csg::Op::subtract;
    }
    CHECK(sum(list_sizes(text, "face_indices")) ==
          long(w.geometry.triangles.size()) + csg_triangles);
    CHECK(count(text, "difference {") == differences);
    CHECK(differences >= 2); // the die: its pips and its edges cut away
    CHECK(count(text, "union {") == int(w.geometry.csg.size()));
    // The die's plastic refracts.
    CHECK(count(text, "interior { ior 1.5 }") >= 1);
    // Every texture the scene names exists and reads back at the size written.
    const std::regex png(R"re(png "([^"]+)")re");
    int files = 0;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), png);
         it != std::sregex_iterator(); ++it, ++files) {
        const fs::path file = dir / (*it)[1].str();
        REQUIRE(fs::exists(file));
        CHECK(image_pixels(file.string()) > 0);
    }
    CHECK(files >= 3); // felt, card faces, machine marks
    CHECK(text.find("bump_map") != std::string::npos);
    fs::remove_all(dir);
}
