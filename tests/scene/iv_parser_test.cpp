// scene/iv_parser.h: node syntax, fields and their defaults, DEF/USE, and every syntax error
// with its position.

#include <string>

#include "scene/iv_parser.h"
#include "tests/support/scene_text.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::scene;
using pips::test::error_of;

namespace {

IvFile parse(const std::string& body, std::vector<Warning>* warnings = nullptr,
             const ReadLimits& limits = {}) {
    WarningSink sink;
    if (warnings) sink = [warnings](const Warning& w) { warnings->push_back(w); };
    return parse_iv(std::string(test::kIvHeader) + body, "t.iv", limits, sink);
}

std::string parse_error(const std::string& body, const ReadLimits& limits = {}) {
    return error_of([&] { parse(body, nullptr, limits); });
}

} // namespace

TEST_CASE("nodes, children and field values", "[iv][parser]") {
    const IvFile f = parse(R"(
Separator {
  renderCaching OFF
  Material { diffuseColor [ 1 0 0, 0 1 0 ] shininess 0.5 }
  Transform { translation 1 2 3 rotation 0 1 0 1.5 }
  Cylinder { parts (SIDES | TOP) radius 0.5 }
  Info { string "hello" }
}
Cube {}
)");
    REQUIRE(f.roots.size() == 2);
    const IvNode& sep = *f.roots[0];
    CHECK(sep.kind() == NodeKind::separator);
    CHECK(sep.pos.line == 3);
    CHECK(sep.get_int("renderCaching") == 0);
    REQUIRE(sep.children.size() == 4);
    const IvNode& mat = *sep.children[0];
    CHECK(mat.field("diffuseColor").floats == std::vector<float>{1, 0, 0, 0, 1, 0});
    CHECK(mat.field("diffuseColor").given);
    CHECK(mat.field("diffuseColor").pos.line == 5);
    CHECK(mat.field("shininess").floats == std::vector<float>{0.5f});
    // Fields not written keep Inventor's defaults.
    CHECK_FALSE(mat.field("ambientColor").given);
    CHECK(mat.field("ambientColor").floats == std::vector<float>{0.2f, 0.2f, 0.2f});
    CHECK(mat.field("transparency").floats == std::vector<float>{0});
    const IvNode& xf = *sep.children[1];
    CHECK(xf.get_vec3("translation").y == 2);
    CHECK(xf.field("rotation").floats == std::vector<float>{0, 1, 0, 1.5f});
    CHECK(xf.get_vec3("scaleFactor").x == 1);
    const IvNode& cyl = *sep.children[2];
    CHECK(cyl.get_int("parts") == (kCylinderSides | kCylinderTop));
    CHECK(cyl.get_float("height") == 2);
    CHECK(sep.children[3]->field("string").text == "hello");
    const IvNode& cube = *f.roots[1];
    CHECK(cube.get_float("width") == 2);
    CHECK(cube.get_float("depth") == 2);
    CHECK(f.stats.nodes.at("Separator") == 1);
    CHECK(f.stats.nodes.at("Cube") == 1);
}

TEST_CASE("the documented defaults of the subset", "[iv][parser]") {
    const IvFile f = parse("PerspectiveCamera {} Material {} IndexedFaceSet {} FaceSet {} "
                           "SpotLight {} ShapeHints {} Normal {} TextureCoordinate2 {} "
                           "Coordinate3 {} Switch {} Texture2 {}");
    const auto& r = f.roots;
    CHECK(r[0]->get_float("heightAngle") == 0.785398f);
    CHECK(r[0]->get_vec3("position").z == 1);
    CHECK(r[0]->get_float("focalDistance") == 5);
    CHECK(r[1]->field("diffuseColor").floats == std::vector<float>{0.8f, 0.8f, 0.8f});
    CHECK(r[1]->field("specularColor").floats == std::vector<float>{0, 0, 0});
    CHECK(r[1]->field("shininess").floats == std::vector<float>{0.2f});
    CHECK(r[2]->field("coordIndex").ints == std::vector<std::int32_t>{0});
    CHECK(r[2]->field("materialIndex").ints == std::vector<std::int32_t>{-1});
    CHECK(r[3]->field("numVertices").ints == std::vector<std::int32_t>{-1});
    CHECK(r[4]->get_float("cutOffAngle") == 0.785398f);
    CHECK(r[4]->get_vec3("direction").z == -1);
    CHECK(r[5]->get_int("faceType") == int(FaceType::convex));
    CHECK(r[5]->get_float("creaseAngle") == 0);
    CHECK(r[6]->field("vector").floats.empty());
    CHECK(r[7]->field("point").floats == std::vector<float>{0, 0});
    CHECK(r[8]->field("point").floats == std::vector<float>{0, 0, 0});
    CHECK(r[9]->get_int("whichChild") == -1);
    CHECK(r[10]->field("filename").text.empty());
    CHECK(r[10]->get_int("wrapS") == 0);
}

TEST_CASE("DEF binds a name when its node is complete; USE shares the node", "[iv][parser]") {
    const IvFile f = parse(R"(
DEF ball Sphere { radius 2 }
Separator { USE ball Translation { translation 1 0 0 } USE ball }
DEF ball Cube {}
USE ball
)");
    REQUIRE(f.roots.size() == 4);
    const IvNode* ball = f.roots[0];
    CHECK(ball->def_name == "ball");
    CHECK(f.roots[1]->children[0] == ball);
    CHECK(f.roots[1]->children[2] == ball);
    // A later DEF rebinds the name for the USEs after it.
    CHECK(f.roots[3] == f.roots[2]);
    CHECK(f.roots[3]->kind() == NodeKind::cube);
    CHECK(f.stats.uses == 3);
    CHECK(f.stats.nodes.at("Sphere") == 1);
    // A node cannot USE itself: its name is not bound yet inside it.
    CHECK(parse_error("DEF loop Separator { USE loop }") ==
          "t.iv:2:26: USE of undefined name 'loop' (a DEF must come before its USE, outside the "
          "node it names)");
}

TEST_CASE("syntax errors name the place and what was expected", "[iv][parser]") {
    CHECK(parse_error("Separator {\n  Materail { }\n}") ==
          "t.iv:3:3: unknown node or field 'Materail' in Separator (did you mean 'Material'?)");
    CHECK(parse_error("Separator Material {}") ==
          "t.iv:2:11: expected '{' after Separator, found 'Material'");
    CHECK(parse_error("Cube { widht 3 }") ==
          "t.iv:2:8: unknown field 'widht' of Cube (did you mean 'width'?); its fields are "
          "width, height, depth");
    CHECK(parse_error("Frobnicator { }") ==
          "t.iv:2:1: unknown node type 'Frobnicator' (docs/scene-format.md lists the supported "
          "ones)");
    CHECK(parse_error("Material { diffuseColor 1 0 0 Sphere {} }") ==
          "t.iv:2:31: Material cannot have children: expected one of its fields (ambientColor, "
          "diffuseColor, specularColor, emissiveColor, shininess, transparency) or '}', found "
          "'Sphere' (is a '}' missing?)");
    CHECK(parse_error("USE nothing") ==
          "t.iv:2:5: USE of undefined name 'nothing' (a DEF must come before its USE, outside "
          "the node it names)");
    CHECK(parse_error("DEF 9lives Cube {}") ==
          "t.iv:2:5: bad name '9lives' after DEF: names are letters, digits and '_', not "
          "starting with a digit");
    CHECK(parse_error("DEF a USE b") == "t.iv:2:7: expected a node type after DEF a, found 'USE'");
    CHECK(parse_error("Cube { width [ 2 ] }") ==
          "t.iv:2:14: expected a number of Cube width, found '['");
    CHECK(parse_error("MaterialBinding { value PER_FACES }") ==
          "t.iv:2:25: bad value 'PER_FACES' for MaterialBinding value: expected one of DEFAULT, "
          "OVERALL, PER_PART, PER_PART_INDEXED, PER_FACE, PER_FACE_INDEXED, PER_VERTEX, "
          "PER_VERTEX_INDEXED (did you mean 'PER_FACE'?)");
    CHECK(parse_error("PointLight { on maybe }") ==
          "t.iv:2:17: expected TRUE or FALSE for PointLight on, found 'maybe'");
    CHECK(parse_error("Cylinder { parts (SIDES TOP) }") ==
          "t.iv:2:25: expected '|' or ')' in the bit mask of Cylinder parts, found 'TOP'");
    CHECK(parse_error("Texture2 { image 1 1 3 0xff0000 }") ==
          "t.iv:2:12: Texture2 field 'image' (an inline image) is not supported: give a "
          "filename");
    CHECK(parse_error("[ Cube {} ]") ==
          "t.iv:2:1: expected a node (a type name such as Separator, or DEF or USE), found '['");
}

TEST_CASE("unbalanced braces and brackets, truncated files", "[iv][parser]") {
    CHECK(parse_error("Separator {\n  Cube {}\n") ==
          "t.iv:4:1: unexpected end of file: expected '}' to close the Separator at 2:1");
    CHECK(parse_error("Cube {}\n}") == "t.iv:3:1: unexpected '}': no node is open here");
    CHECK(parse_error("Coordinate3 { point [ 0 0 0, 1 0 0 }") ==
          "t.iv:2:36: expected a value or ']' in Coordinate3 point (the '[' at 2:21 is not "
          "closed), found '}'");
    CHECK(parse_error("Coordinate3 { point [ 0 0 0, 1 0 ] }") ==
          "t.iv:2:34: expected number 3 of 3 of a value in Coordinate3 point, found ']'");
    CHECK(parse_error("IndexedFaceSet { coordIndex [ 0, 1, 2") ==
          "t.iv:2:38: expected a value or ']' in IndexedFaceSet coordIndex (the '[' at 2:29 is "
          "not closed), found end of file");
    CHECK(parse_error("Separator { Transform { translation 1 2") ==
          "t.iv:2:40: expected a number of Transform translation, found end of file");
    CHECK(parse_error("DEF") == "t.iv:2:4: expected a name after DEF, found end of file");
    CHECK(parse_error("Separator") == "t.iv:2:10: expected '{' after Separator, found end of file");
}

TEST_CASE("numbers in fields: NaN, infinity, overflow and bad integers", "[iv][parser]") {
    CHECK(parse_error("Sphere { radius nan }") ==
          "t.iv:2:17: expected a number of Sphere radius, found 'nan': NaN and infinity are not "
          "valid scene values");
    CHECK(parse_error("Translation { translation 1 inf 0 }").find("t.iv:2:29:") == 0);
    CHECK(parse_error("Coordinate3 { point [ 1e39 0 0 ] }") ==
          "t.iv:2:23: number '1e39' overflows a float (largest 3.4e38) in a number of "
          "Coordinate3 point");
    CHECK(parse_error("IndexedFaceSet { coordIndex [ 0, 1, 99999999999 ] }") ==
          "t.iv:2:37: integer '99999999999' is out of range (a 32-bit integer) in an integer of "
          "IndexedFaceSet coordIndex");
    CHECK(parse_error("IndexedFaceSet { coordIndex [ 0, 1.5 ] }") ==
          "t.iv:2:34: expected an integer of IndexedFaceSet coordIndex (an integer), found '1.5'");
}

TEST_CASE("nesting deeper than the limit is an error, not a stack overflow", "[iv][parser]") {
    const std::string deep(100000, '{');
    CHECK(parse_error("Separator " + deep) ==
          "t.iv:2:12: expected a field name, a child node or '}' in Separator, found '{'");
    std::string nested;
    for (int i = 0; i < 100000; ++i) nested += "Separator {";
    CHECK(parse_error(nested) == "t.iv:2:11001: nodes are nested deeper than 1000 levels");
    ReadLimits small;
    small.max_depth = 3;
    CHECK(parse_error("Group { Group { Group { Cube {} } } }", small) ==
          "t.iv:2:25: nodes are nested deeper than 3 levels");
    CHECK_NOTHROW(parse("Group { Group { Cube {} } }", nullptr, small));
}

TEST_CASE("an empty scene is read with a warning", "[iv][parser]") {
    std::vector<Warning> w;
    const IvFile f = parse("# nothing here\n", &w);
    CHECK(f.roots.empty());
    REQUIRE(w.size() == 1);
    CHECK(format_warning(w[0]) == "t.iv:3:1: warning: the file has no nodes: the scene is empty");
}

TEST_CASE("name flags are read from DEF names, with warnings where they cannot act",
          "[iv][parser]") {
    std::vector<Warning> w;
    const IvFile f = parse(R"(
DEF card_difftex_bumpmap Separator { }
DEF red_useCSG Material { }
DEF marks_bumpmap_useCSG Texture2 { }
DEF plain Cube { }
DEF decal_difftexmode Texture2 { }
)",
                           &w);
    CHECK(f.roots[0]->flags.has_map(MapSlot::diffuse));
    CHECK(f.roots[0]->flags.has_map(MapSlot::bump));
    CHECK(f.roots[0]->flags.base == "card");
    CHECK(f.roots[3]->flags.empty());
    CHECK(f.stats.flags.at("bumpmap") == 2);
    CHECK(f.stats.flags.at("useCSG") == 2);
    CHECK(f.roots[4]->flags.has_map(MapSlot::diffuse));
    REQUIRE(w.size() == 3);
    CHECK(w[2].message == "the mode of flag 'difftexmode' in DEF name 'decal_difftexmode' has no "
                          "effect on a Texture2: the texture fills the slot, and decal or "
                          "modulate is the shape's flag");
    CHECK(format_warning(w[0]) ==
          "t.iv:4:5: warning: the name flags of DEF name 'red_useCSG' have no effect on a "
          "Material (put them on the shape or on its Separator)");
    CHECK(w[1].pos.line == 5);
    CHECK(w[1].message.find("flag 'useCSG' in DEF name 'marks_bumpmap_useCSG' has no effect on a "
                            "Texture2") == 0);
    CHECK(f.stats.warnings == 3);
}

TEST_CASE("is_valid_def_name", "[iv][parser]") {
    CHECK(is_valid_def_name("a"));
    CHECK(is_valid_def_name("_x9_y"));
    CHECK_FALSE(is_valid_def_name(""));
    CHECK_FALSE(is_valid_def_name("9a"));
    CHECK_FALSE(is_valid_def_name("a-b"));
    CHECK_FALSE(is_valid_def_name("a.b"));
}
