// scene/iv_convert.h: Inventor's traversal state and what shapes, lights and the camera become.

#include <cmath>

#include "scene/iv_convert.h"
#include "tests/support/scene_text.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::scene;
using pips::test::read_scene;
using pips::test::scene_error;

namespace {

constexpr float kHalfPi = 1.5707963f;

bool near(const Vec3& a, const Vec3& b, float eps = 1e-5f) {
    return length(a - b) <= eps;
}

bool near(const Affine& a, const Affine& b, float eps = 1e-5f) {
    return near(a.cx, b.cx, eps) && near(a.cy, b.cy, eps) && near(a.cz, b.cz, eps) &&
           near(a.p, b.p, eps);
}

/// The object-to-world transform of the only shape of a scene.
Affine shape_matrix(const std::string& body) {
    const Description d = read_scene(body);
    REQUIRE(d.shapes.size() == 1);
    return d.shapes[0].object_to_world;
}

} // namespace

TEST_CASE("Transform is T * C * R * SO * S * SO^-1 * C^-1", "[iv][convert]") {
    const Vec3 t{1, 2, 3}, c{0.5f, -1, 2}, s{2, 3, 0.5f};
    const Vec3 axis{0, 0, 1}, so_axis{1, 1, 0};
    const float angle = 0.7f, so_angle = 0.3f;
    const Affine expected = Affine::translate(t) * Affine::translate(c) *
                            Affine::rotate(axis, angle) * Affine::rotate(so_axis, so_angle) *
                            Affine::scale(s) * Affine::rotate(so_axis, -so_angle) *
                            Affine::translate(-c);
    CHECK(near(transform_matrix(t, axis, angle, s, so_axis, so_angle, c), expected));
    CHECK(near(shape_matrix("Transform { translation 1 2 3 rotation 0 0 1 0.7 scaleFactor 2 3 0.5 "
                            "scaleOrientation 1 1 0 0.3 center 0.5 -1 2 } Sphere {}"),
               expected));
    // A point: scale about the centre first, translation last.
    const Affine m = shape_matrix("Transform { translation 10 0 0 scaleFactor 2 2 2 center 1 0 "
                                  "0 } Cube {}");
    CHECK(near(m.point({2, 0, 0}), {13, 0, 0}));
}

TEST_CASE("transforms accumulate: the later node applies first", "[iv][convert]") {
    const Affine m = shape_matrix("Translation { translation 5 0 0 } Rotation { rotation 0 0 1 "
                                  "1.5707963 } Scale { scaleFactor 2 1 1 } Sphere {}");
    // (1, 0, 0) -> scale (2, 0, 0) -> rotate (0, 2, 0) -> translate (5, 2, 0).
    CHECK(near(m.point({1, 0, 0}), {5, 2, 0}));
}

TEST_CASE("MatrixTransform is row-major for row vectors, like Translation and Rotation",
          "[iv][convert]") {
    const Affine from_matrix =
        shape_matrix("MatrixTransform { matrix 1 0 0 0  0 1 0 0  0 0 1 0  1 2 3 1 } Sphere {}");
    CHECK(near(from_matrix, Affine::translate({1, 2, 3})));
    // A rotation of 90 degrees about z maps x to y: with row vectors its first row is (0 1 0).
    const Affine rot =
        shape_matrix("MatrixTransform { matrix 0 1 0 0  -1 0 0 0  0 0 1 0  0 0 0 1 } Sphere {}");
    CHECK(near(rot, shape_matrix("Rotation { rotation 0 0 1 1.5707963 } Sphere {}")));
    CHECK(near(rot.point({1, 0, 0}), {0, 1, 0}));
    // Rotate then translate, in one matrix and as two nodes.
    const Affine both =
        shape_matrix("MatrixTransform { matrix 0 1 0 0  -1 0 0 0  0 0 1 0  4 5 6 1 } Sphere {}");
    CHECK(near(both, shape_matrix("Translation { translation 4 5 6 } Rotation { rotation 0 0 1 "
                                  "1.5707963 } Sphere {}")));
    // w != 1 divides.
    CHECK(near(shape_matrix("MatrixTransform { matrix 2 0 0 0  0 2 0 0  0 0 2 0  2 0 0 2 } "
                            "Sphere {}"),
               Affine::translate({1, 0, 0})));
    CHECK(scene_error("MatrixTransform { matrix 1 0 0 1  0 1 0 0  0 0 1 0  0 0 0 1 }") ==
          "t.iv:2:26: MatrixTransform is projective: its last column must be 0 0 0 w with w != 0 "
          "(Inventor matrices are written row by row for row vectors, translation in the last "
          "row)");
}

TEST_CASE("Separator restores the state; Group and a Switch's child do not", "[iv][convert]") {
    const Description d = read_scene(R"(
Separator {
  Translation { translation 1 0 0 }
  Material { diffuseColor 1 0 0 }
  Sphere {}
}
Sphere {}
Group {
  Translation { translation 0 2 0 }
  Material { diffuseColor 0 1 0 }
}
Sphere {}
Switch { whichChild 0 Translation { translation 0 0 3 } Cube {} }
Sphere {}
)");
    REQUIRE(d.shapes.size() == 4);
    CHECK(near(d.shapes[0].object_to_world.p, {1, 0, 0}));
    CHECK(d.materials[d.shapes[0].part_materials[0]].diffuse.x == 1);
    CHECK(near(d.shapes[1].object_to_world.p, {0, 0, 0}));
    CHECK(d.materials[d.shapes[1].part_materials[0]].diffuse.y == 0.8f);
    CHECK(near(d.shapes[2].object_to_world.p, {0, 2, 0}));
    CHECK(d.materials[d.shapes[2].part_materials[0]].diffuse.y == 1);
    CHECK(near(d.shapes[3].object_to_world.p, {0, 2, 3}));
}

TEST_CASE("Switch: whichChild -1 none, -3 all, -2 inherit, out of range an error",
          "[iv][convert]") {
    CHECK(read_scene("Switch { Sphere {} Cube {} }").shapes.empty());
    CHECK(read_scene("Switch { whichChild -3 Sphere {} Cube {} }").shapes.size() == 2);
    const Description one = read_scene("Switch { whichChild 1 Sphere {} Cube {} }");
    REQUIRE(one.shapes.size() == 1);
    CHECK(one.shapes[0].kind == ShapeKind::cube);
    const Description inherit =
        read_scene("Switch { whichChild 1 Sphere {} Switch { whichChild -2 Sphere {} Cube {} } }");
    REQUIRE(inherit.shapes.size() == 1);
    CHECK(inherit.shapes[0].kind == ShapeKind::cube);
    CHECK(scene_error("Switch { whichChild 2 Sphere {} Cube {} }") ==
          "t.iv:2:21: Switch whichChild 2 is out of range: it has 2 children (0..1); -1 is none, "
          "-2 inherit, -3 all");
    // An unchosen child is still parsed: its DEF can be USEd.
    CHECK(read_scene("Switch { DEF hidden Cube { width 3 } } USE hidden").shapes.at(0).size.x == 3);
}

TEST_CASE("USE instances its node under the current transform", "[iv][convert]") {
    const Description d = read_scene(R"(
DEF pip Separator { Coordinate3 { point [ 0 0 0, 1 0 0, 0 1 0 ] } FaceSet {} }
Translation { translation 0 0 5 }
USE pip
)");
    REQUIRE(d.meshes.size() == 2);
    CHECK(near(d.meshes[1].positions[0], {0, 0, 5}));
    CHECK(d.meshes[1].name == "pip");
    CHECK(d.stats.uses == 1);
}

TEST_CASE("shapes: fields, parts, bad values, singular transforms", "[iv][convert]") {
    const Description d = read_scene(
        "Cylinder { radius 0.5 height 3 parts (TOP | BOTTOM) } Cube { width 1 height 2 depth 3 }");
    REQUIRE(d.shapes.size() == 2);
    CHECK(d.shapes[0].kind == ShapeKind::cylinder);
    CHECK(d.shapes[0].radius == 0.5f);
    CHECK(d.shapes[0].height == 3);
    CHECK(d.shapes[0].cylinder_parts == (kCylinderTop | kCylinderBottom));
    CHECK(d.shapes[1].size.z == 3);
    const AABB b = bounds(d);
    CHECK(near(b.lo, {-0.5f, -1.5f, -1.5f}, 1e-4f));
    CHECK(near(b.hi, {0.5f, 1.5f, 1.5f}, 1e-4f));
    CHECK(scene_error("Sphere { radius -1 }") ==
          "t.iv:2:17: Sphere radius must be greater than 0, found -1");
    CHECK(scene_error("Cube { depth 0 }") ==
          "t.iv:2:14: Cube depth must be greater than 0, found 0");
    CHECK(scene_error("Scale { scaleFactor 1 0 1 } Sphere {}") ==
          "t.iv:2:29: Sphere is under a singular transform (determinant 0: a Scale with a zero "
          "factor?)");
    CHECK(scene_error("Scale { scaleFactor 1e30 1e30 1e30 } Scale { scaleFactor 1e30 1 1 } "
                      "DEF big Cube {}") ==
          "t.iv:2:69: Cube big is under a transform that overflows the float range");
    CHECK(scene_error("Rotation { rotation 0 0 0 1 }") ==
          "t.iv:2:21: Rotation rotation has a zero (or overflowing) axis with angle 1: expected "
          "'x y z angle' with a direction");
    CHECK(read_scene("Rotation { rotation 0 0 0 0 } Sphere {}").shapes.size() == 1);
}

TEST_CASE("per-part materials of cubes and cylinders", "[iv][convert]") {
    const Description d = read_scene(R"(
Material { diffuseColor [ 1 0 0, 0 1 0, 0 0 1, 1 1 0, 0 1 1, 1 0 1 ] }
MaterialBinding { value PER_PART }
Cube {}
Cylinder {}
Sphere {}
)");
    const Shape& cube = d.shapes[0];
    for (int i = 0; i < 6; ++i) {
        INFO(i);
        CHECK(d.materials[cube.part_materials[std::size_t(i)]].diffuse.z ==
              (i == 2 || i == 4 || i == 5 ? 1.0f : 0.0f));
    }
    const Shape& cyl = d.shapes[1];
    CHECK(d.materials[cyl.part_materials[1]].diffuse.y == 1);
    CHECK(cyl.part_materials[3] == cyl.part_materials[0]);
    const Shape& sphere = d.shapes[2];
    CHECK(sphere.part_materials[5] == sphere.part_materials[0]);
    CHECK(scene_error("Material { diffuseColor [ 1 0 0, 0 1 0 ] } MaterialBinding { value "
                      "PER_FACE } Cube {}") ==
          "t.iv:2:79: Cube has 6 parts bound PER_PART, but the Material at 2:1 has 2 values "
          "(0..1)");
}

TEST_CASE("materials: values, checks, sharing", "[iv][convert]") {
    const Description d = read_scene(
        "Material { ambientColor 0.1 0.2 0.3 specularColor 0.5 0.5 0.5 emissiveColor 0 0 1 "
        "shininess 0.7 transparency 0.25 } Sphere {} Cube {} DEF glass_ior1p5_refl0p3 Sphere {}");
    REQUIRE(d.materials.size() == 2);
    const Material& m = d.materials[0];
    CHECK(m.ambient.y == 0.2f);
    CHECK(m.diffuse.x == 0.8f);
    CHECK(m.emissive.z == 1);
    CHECK(m.shininess == 0.7f);
    CHECK(m.transparency == 0.25f);
    CHECK(m.index_of_refraction == 1.5f); // glass, unless a flag says otherwise
    CHECK(m.reflectivity.x == 0.5f);      // the specular colour
    CHECK(d.shapes[1].part_materials[0] == 0);
    const Material& glass = d.materials[d.shapes[2].part_materials[0]];
    CHECK(glass.name == "glass_ior1p5_refl0p3");
    CHECK(glass.index_of_refraction == 1.5f);
    CHECK(glass.reflectivity.y == 0.3f);
    const Material defaults = read_scene("Sphere {}").materials.at(0);
    CHECK(defaults.ambient.x == 0.2f);
    CHECK(defaults.diffuse.x == 0.8f);
    CHECK(defaults.specular.x == 0);
    CHECK(defaults.shininess == 0.2f);
    CHECK(scene_error("Material { diffuseColor [ 1 1 1, 1 -0.5 1 ] }") ==
          "t.iv:2:25: Material diffuseColor value 1 has a negative component (-0.5): colours are "
          "0 or more");
    CHECK(scene_error("Material { transparency 1.5 }") ==
          "t.iv:2:25: Material transparency value 0 is 1.5: expected 0 to 1");
}

TEST_CASE("texture maps: slots from flags, images from Texture2, paths beside the scene",
          "[iv][convert]") {
    std::vector<Warning> w;
    const Description d =
        scene::read_iv(std::string(test::kIvHeader) + R"(
Separator {
  Texture2 { filename "faces/ace.png" wrapT CLAMP }
  DEF marks_bumpmap Texture2 { filename "/abs/marks.png" }
  DEF ace_difftex_bumpmap_spectexmode_shinymap Cube {}
  DEF other Sphere {}
}
DEF lonely_transmap Sphere {}
)",
                       "scenes/card.iv", "scenes", {}, [&](const Warning& x) { w.push_back(x); });
    REQUIRE(d.shapes.size() == 3);
    const Material& ace = d.materials[d.shapes[0].part_materials[0]];
    CHECK(ace.map(MapSlot::diffuse).path == "scenes/faces/ace.png");
    CHECK(ace.map(MapSlot::diffuse).mode == MapMode::decal);
    CHECK(ace.map(MapSlot::diffuse).wrap_s == Wrap::repeat);
    CHECK(ace.map(MapSlot::diffuse).wrap_t == Wrap::clamp);
    CHECK(ace.map(MapSlot::specular).path == "scenes/faces/ace.png");
    CHECK(ace.map(MapSlot::specular).mode == MapMode::modulate);
    CHECK(ace.map(MapSlot::shininess).mode == MapMode::modulate);
    CHECK(ace.map(MapSlot::bump).path == "/abs/marks.png");
    CHECK(ace.map(MapSlot::ambient).path.empty());
    // A shape without map flags has no maps, whatever Texture2 is current.
    const Material& other = d.materials[d.shapes[1].part_materials[0]];
    for (const TextureMap& m : other.maps) CHECK(m.path.empty());
    // A map flag with no texture in effect: a warning, the map left out.
    const Material& lonely = d.materials[d.shapes[2].part_materials[0]];
    CHECK(lonely.map(MapSlot::transparency).path.empty());
    REQUIRE(w.size() == 1);
    CHECK(format_warning(w[0]) ==
          "scenes/card.iv:9:1: warning: flag 'transmap' of 'lonely_transmap' asks for a "
          "transparency map but no Texture2 with a filename is in effect; the map is left out");
}

TEST_CASE("the current DEF name: a group's name applies inside it, a shape's own wins",
          "[iv][convert]") {
    const Description d = read_scene(R"(
DEF die_useCSG Separator {
  Cube {}
  DEF pip_ior1p5 Sphere {}
}
Sphere {}
)");
    REQUIRE(d.shapes.size() == 3);
    CHECK(d.shapes[0].name == "die_useCSG");
    CHECK(d.shapes[0].csg_operand);
    CHECK(d.shapes[1].name == "pip_ior1p5");
    CHECK_FALSE(d.shapes[1].csg_operand);
    CHECK(d.shapes[2].name.empty());
    CHECK(d.stats.flags.at("useCSG") == 1);
    // A shape's own name hides the group's flags: said once per shape node.
    std::vector<Warning> w;
    const Description hidden = read_scene(R"(
DEF card_difftex_useCSG Separator {
  Texture2 { filename "card.png" }
  DEF face Cube {}
  DEF corner_useCSG Sphere {}
  DEF both_useCSG_difftex Sphere {}
}
USE card_difftex_useCSG
)",
                                          &w);
    CHECK(hidden.shapes.size() == 6);
    REQUIRE(w.size() == 2);
    CHECK(format_warning(w[0]) ==
          "t.iv:5:3: warning: the DEF name 'face' of this Cube hides 'difftex', 'useCSG' of "
          "'card_difftex_useCSG': a shape takes its flags from one name, its own (repeat them "
          "there)");
    CHECK(w[1].message.find("the DEF name 'corner_useCSG' of this Sphere hides 'difftex' of") == 0);
}

TEST_CASE("lights: world transform, defaults, off, errors", "[iv][convert]") {
    const Description d = read_scene(R"(
Translation { translation 0 10 0 }
PointLight { color 1 0.5 0 intensity 0.5 }
Rotation { rotation 1 0 0 1.5707963 }
DirectionalLight {}
SpotLight { location 0 0 0 direction 0 0 -2 cutOffAngle 0.5 dropOffRate 0.25 }
PointLight { on FALSE }
)");
    REQUIRE(d.lights.size() == 3);
    const Light& p = d.lights[0];
    CHECK(p.kind == LightKind::point);
    CHECK(near(p.position, {0, 10, 1}));
    CHECK(p.colour.y == 0.5f);
    CHECK(p.intensity == 0.5f);
    const Light& dir = d.lights[1];
    CHECK(dir.kind == LightKind::directional);
    // (0, 0, -1) turned 90 degrees about x points along +y.
    CHECK(near(dir.direction, {0, 1, 0}));
    const Light& spot = d.lights[2];
    CHECK(spot.kind == LightKind::spot);
    CHECK(near(spot.position, {0, 10, 0}));
    CHECK(near(spot.direction, {0, 1, 0}));
    CHECK(spot.cut_off_angle == 0.5f);
    CHECK(spot.drop_off_rate == 0.25f);
    CHECK(d.stats.lights_off == 1);
    CHECK(scene_error("DirectionalLight { direction 0 0 0 }") ==
          "t.iv:2:30: DirectionalLight direction is zero (or degenerate under its transform): a "
          "light needs a direction");
    CHECK(scene_error("PointLight { intensity -1 }") ==
          "t.iv:2:24: PointLight intensity must be 0 or more, found -1");
    CHECK(scene_error("SpotLight { dropOffRate 2 }") ==
          "t.iv:2:25: SpotLight dropOffRate must be 0 to 1, found 2");
}

TEST_CASE("area lights: a tagged 4-vertex face becomes a light, not geometry", "[iv][convert]") {
    std::vector<Warning> w;
    const Description d = read_scene(R"(
DEF lamp_arealight Separator {
  Material { emissiveColor 5 4 3 }
  Translation { translation 0 3 0 }
  Coordinate3 { point [ -1 0 -1, 1 0 -1, 1 0 1, -1 0 1 ] }
  IndexedFaceSet { coordIndex [ 0, 3, 2, 1 ] }
}
)",
                                     &w);
    CHECK(d.meshes.empty());
    REQUIRE(d.lights.size() == 1);
    const Light& a = d.lights[0];
    CHECK(a.kind == LightKind::area);
    CHECK(a.name == "lamp_arealight");
    CHECK(near(a.corner, {-1, 3, -1}));
    CHECK(near(a.edge_u, {0, 0, 2}));
    CHECK(near(a.edge_v, {2, 0, 0}));
    // The face's counter-clockwise side, by the right-hand rule over 0 3 2 1, is up: +y, along
    // edge_u x edge_v.
    CHECK(near(normalize(cross(a.edge_u, a.edge_v)), {0, 1, 0}));
    CHECK(a.colour.x == 5);
    CHECK(a.intensity == 1);
    CHECK(w.empty());
    const std::string quad = "Coordinate3 { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0, 3 3 0 ] }\n";
    CHECK(scene_error(quad + "DEF l_arealight FaceSet { numVertices [ 3 ] }") ==
          "t.iv:3:1: flag 'arealight' of 'l_arealight': an area light is one face of 4 "
          "vertices, this FaceSet has 1 face (the first of 3 vertices)");
    CHECK(scene_error(quad + "DEF l_arealight IndexedFaceSet { coordIndex [ 0, 1, 4, 3 ] }") ==
          "t.iv:3:1: area light 'l_arealight': its 4 vertices are not a parallelogram (v0 + "
          "(v1 - v0) + (v3 - v0) must be v2)");
    CHECK(scene_error("DEF l_arealight Sphere {}") ==
          "t.iv:2:1: flag 'arealight' of 'l_arealight' on a Sphere: an area light is a FaceSet "
          "or IndexedFaceSet of one 4-vertex face");
    CHECK(scene_error(quad + "DEF l_arealight_useCSG FaceSet { numVertices 4 }") ==
          "t.iv:3:1: 'l_arealight_useCSG' has both 'arealight' and 'useCSG': a light is not a "
          "CSG operand");
    w.clear();
    read_scene(quad + "DEF dark_arealight FaceSet { numVertices 4 }", &w);
    REQUIRE(w.size() == 1);
    CHECK(w[0].message == "area light 'dark_arealight' has emissiveColor 0 0 0 in its Material "
                          "and gives no light");
}

TEST_CASE("camera: the first PerspectiveCamera, placed by the transforms before it",
          "[iv][convert]") {
    std::vector<Warning> w;
    const Description d = read_scene(R"(
Translation { translation 0 1 0 }
PerspectiveCamera { position 0 0 10 orientation 0 1 0 1.5707963 heightAngle 0.5
                    aspectRatio 1.5 nearDistance 0.1 farDistance 100 focalDistance 10 }
PerspectiveCamera { }
)",
                                     &w);
    REQUIRE(d.camera);
    const Camera& c = *d.camera;
    CHECK(near(c.position, {0, 1, 10}));
    // -z turned 90 degrees about y looks along -x.
    CHECK(near(c.forward, {-1, 0, 0}));
    CHECK(near(c.up, {0, 1, 0}));
    CHECK(c.height_angle == 0.5f);
    CHECK(c.aspect_ratio == 1.5f);
    CHECK(c.near_distance == 0.1f);
    CHECK(c.far_distance == 100);
    REQUIRE(w.size() == 1);
    CHECK(w[0].message == "a second PerspectiveCamera is ignored: the first, at 4:1, is used");
    CHECK_FALSE(read_scene("Sphere {}").camera);
    CHECK(read_scene("PerspectiveCamera {}").camera->height_angle == 0.785398f);
    CHECK(scene_error("PerspectiveCamera { heightAngle 4 }") ==
          "t.iv:2:33: PerspectiveCamera heightAngle must be between 0 and pi radians, found 4");
}

TEST_CASE("USE chains that multiply are stopped by the limits", "[iv][convert]") {
    // Each level doubles: 2^40 spheres if nothing stopped it.
    std::string text = "DEF a0 Sphere {}\n";
    for (int i = 1; i <= 40; ++i)
        text += "DEF a" + std::to_string(i) + " Group { USE a" + std::to_string(i - 1) + " USE a" +
                std::to_string(i - 1) + " }\n";
    ReadLimits limits;
    limits.max_node_visits = 100000;
    const std::string e = scene_error(text, limits);
    CHECK(e.find("the scene expands to more than 100000 node instances through USE") !=
          std::string::npos);
    // Triangles: a mesh of 2 triangles used 8 times against a limit of 10.
    std::string mesh = "DEF m Separator { Coordinate3 { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0 ] } "
                       "IndexedFaceSet { coordIndex [ 0, 1, 2, 3 ] } }\n";
    for (int i = 0; i < 7; ++i) mesh += "USE m\n";
    limits = {};
    limits.max_triangles = 10;
    CHECK(scene_error(mesh, limits) ==
          "t.iv:2:72: with the 2 triangles of this IndexedFaceSet the scene passes its limit of "
          "10 triangles (is a big mesh USEd many times?)");
    CHECK(test::read_scene(mesh).triangle_count() == 16);
}

TEST_CASE("USE nesting deeper than the limit is an error", "[iv][convert]") {
    ReadLimits limits;
    limits.max_depth = 10;
    std::string text = "DEF g0 Group { Sphere {} }\n";
    for (int i = 1; i <= 12; ++i)
        text += "DEF g" + std::to_string(i) + " Group { USE g" + std::to_string(i - 1) + " }\n";
    text += "USE g12\n";
    CHECK(scene_error(text, limits)
              .find("nodes are nested deeper than 10 levels (counting the "
                    "nodes that USE brings in)") != std::string::npos);
}
