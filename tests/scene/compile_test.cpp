// scene/compile.h: a scene file's description becomes the World the renderer traces.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "scene/compile.h"
#include "scene/load.h"
#include "tests/support/scene_text.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::error_of;
using pips::test::read_scene;

namespace {

const char* kShapes = R"(
PerspectiveCamera { position 0 1.5 6 heightAngle 0.6 }
PointLight { location 3 5 5 intensity 0.5 color 1 0.5 0.25 }
Material { diffuseColor 0.8 0.2 0.2 specularColor 0.5 0.5 0.5 shininess 0.5 }
Sphere { radius 1 }
Transform { translation 2.2 0 0 }
Material { diffuseColor 0.2 0.6 0.9 }
Cylinder { radius 0.6 height 2 }
Transform { translation -4.4 0 0 }
Cube { width 1.4 height 1.4 depth 1.4 }
Coordinate3 { point [ -6 -1 -6, 6 -1 -6, 6 -1 6, -6 -1 6 ] }
IndexedFaceSet { coordIndex [ 0, 3, 2, 1, -1 ] }
)";

} // namespace

TEST_CASE("shapes, meshes, materials, lights and camera reach the world", "[scene][compile]") {
    std::vector<scene::Warning> warnings;
    const World w = scene::compile_scene(read_scene(kShapes),
                                         [&](const scene::Warning& x) { warnings.push_back(x); });
    CHECK(warnings.empty());
    CHECK(w.geometry.triangle_count() == 2);
    CHECK(w.geometry.shape_count() == 3);
    REQUIRE(w.lights.size() == 1);
    CHECK(w.lights[0].position.x == 3.0f);
    CHECK(w.lights[0].intensity.y == Approx(0.25f)); // colour times intensity
    CHECK(w.camera.position.y == 1.5f);
    CHECK(w.camera.height_angle == Approx(0.6f));
    // A ray down the middle hits the sphere, red; one to the right the blue cylinder.
    const Hit sphere = w.geometry.intersect1(Ray{{0, 0, 6}, {0, 0, -1}, 0.0f, kInf});
    REQUIRE(sphere.prim >= 0);
    CHECK(sphere.t == Approx(5.0f));
    CHECK(w.materials[std::size_t(w.material_of(sphere))].diffuse.x == Approx(0.8f));
    CHECK(w.materials[std::size_t(w.material_of(sphere))].shininess == Approx(0.5f));
    const Hit cylinder = w.geometry.intersect1(Ray{{2.2f, 0, 6}, {0, 0, -1}, 0.0f, kInf});
    REQUIRE(cylinder.prim >= 0);
    CHECK(cylinder.t == Approx(5.4f));
    CHECK(w.materials[std::size_t(w.material_of(cylinder))].diffuse.z == Approx(0.9f));
    // The cube keeps the blue material (Material nodes accumulate); the floor too.
    const Hit cube = w.geometry.intersect1(Ray{{-2.2f, 0, 6}, {0, 0, -1}, 0.0f, kInf});
    REQUIRE(cube.prim >= 0);
    CHECK(cube.t == Approx(5.3f));
    // The transforms accumulate too: the floor sits 2.2 to the left.
    const Hit floor = w.geometry.intersect1(Ray{{0, 5, 4}, {0, -1, 0}, 0.0f, kInf});
    REQUIRE(floor.prim >= 0);
    CHECK(floor.t == Approx(6.0f));
}

TEST_CASE("light kinds reach the world; a missing texture is an error or, asked, a warning",
          "[scene][compile]") {
    const std::string text =
        "DirectionalLight { direction 0 -1 0 }\n"
        "SpotLight { location 0 5 0 direction 0 -1 0 cutOffAngle 0.3 dropOffRate 0.5 }\n"
        "Material { transparency 0.5 }\nSphere {}\n"
        "Texture2 { filename \"wood.png\" }\nDEF a_difftex Cube {}\n"
        "DEF b_difftex Cube {}\n";
    CHECK_THROWS_WITH(scene::compile_scene(read_scene(text)), Catch::Contains("wood.png") &&
                                                                  Catch::Contains("a_difftex") &&
                                                                  Catch::Contains("difftex"));
    std::vector<scene::Warning> warnings;
    scene::CompileOptions options;
    options.missing_textures_warn = true;
    const World w = scene::compile_scene(
        read_scene(text), [&](const scene::Warning& x) { warnings.push_back(x); }, nullptr,
        options);
    REQUIRE(warnings.size() == 2); // one per map left out
    CHECK(warnings[0].message.find("wood.png") != std::string::npos);
    CHECK(w.material_maps.empty()); // nothing was mapped after all
    REQUIRE(w.lights.size() == 2);
    CHECK(w.lights[0].kind == Light::Kind::directional);
    CHECK(w.lights[0].direction.y == -1.0f);
    CHECK(w.lights[1].kind == Light::Kind::spot);
    CHECK(w.lights[1].cut_off_angle == Approx(0.3f));
    CHECK(w.lights[1].drop_off_rate == Approx(0.5f));
    CHECK(w.materials[0].transparency == 0.5f); // rendered: refraction
    CHECK(w.materials[0].ior == 1.5f);
    // No camera: Inventor's viewAll, looking down -z at the whole scene.
    CHECK(w.camera.forward.z == Approx(-1.0f));
    CHECK(w.camera.position.z > 1.0f);
}

TEST_CASE("a scene without lights gets a headlight; an empty one is an error", "[scene][compile]") {
    std::vector<scene::Warning> warnings;
    const World w = scene::compile_scene(read_scene("Sphere {}\n"),
                                         [&](const scene::Warning& x) { warnings.push_back(x); });
    REQUIRE(w.lights.size() == 1);
    CHECK(w.lights[0].position.z == w.camera.position.z);
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0].message.find("headlight") != std::string::npos);
    CHECK(error_of([] {
              scene::compile_scene(read_scene("Material {}\n"));
          }).find("nothing to render") != std::string::npos);
}

TEST_CASE("CSG trees are rendered, each leaf with its own material", "[scene][compile][csg]") {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(PIPS_TEST_TMP) / ("compile." + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "die.iv") << "#Inventor V2.1 ascii\n"
                                     "Material { diffuseColor 0.8 0.1 0.1 }\n"
                                     "DEF body_useCSG Cube { }\n"
                                     "Material { diffuseColor 0.95 0.95 0.95 }\n"
                                     "Translation { translation 0 0 1 }\n"
                                     "DEF pip_useCSG Sphere { radius 0.3 }\n";
    std::ofstream(dir / "die.csg") << "die = - body_useCSG pip_useCSG\n";
    const World w = scene::compile_scene(scene::load_scene(dir / "die.iv"));
    CHECK(w.geometry.shape_count() == 0); // the operands are not shapes of their own
    // Into the pip's hole: its floor is the sphere's surface 0.3 inside the face z = 1, white.
    const Hit pip = w.geometry.intersect1(Ray{{0, 0, 5}, {0, 0, -1}, 0.0f, kInf});
    REQUIRE(pip.prim >= 0);
    CHECK(pip.t == Approx(4.3f));
    CHECK(pip.ng.z > 0.99f); // out of the volume: toward the viewer
    CHECK(w.materials[std::size_t(w.material_of(pip))].diffuse.x == Approx(0.95f));
    // Beside the hole: the cube's face, red.
    const Hit face = w.geometry.intersect1(Ray{{0.7f, 0, 5}, {0, 0, -1}, 0.0f, kInf});
    REQUIRE(face.prim >= 0);
    CHECK(face.t == Approx(4.0f));
    CHECK(w.materials[std::size_t(w.material_of(face))].diffuse.x == Approx(0.8f));
}
