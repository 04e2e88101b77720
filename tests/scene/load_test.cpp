// scene/load.h: scenes from disk with their .csg files, and the catalogue of malformed input:
// each gives one pips::Error naming file, line and column, never a crash or a partial scene.

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "scene/load.h"
#include "tests/support/scene_text.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;
using namespace pips;
using namespace pips::scene;
using pips::test::error_of;

namespace {

/// A folder of this test process (CTest runs cases in parallel processes).
fs::path dir() {
    const fs::path d = fs::path(PIPS_TEST_TMP) / ("scene_load." + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir() / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

const char* kDie = R"(#Inventor V2.1 ascii
DEF die Separator {
  DEF body_useCSG Cube {}
  Translation { translation 0 1 0 }
  DEF pip_useCSG Sphere { radius 0.2 }
}
)";

} // namespace

TEST_CASE("load_scene reads the .csg file beside the scene", "[iv][load]") {
    const fs::path iv = write("die.iv", kDie);
    write("die.csg", "die = - body_useCSG pip_useCSG\n");
    const Description d = load_scene(iv);
    CHECK(d.source == iv.string());
    CHECK(d.csg_source == (dir() / "die.csg").string());
    REQUIRE(d.csg_trees.size() == 1);
    CHECK(d.csg_trees[0].nodes.size() == 3);
    CHECK(d.shapes.size() == 2);
    CHECK(d.shapes[0].csg_operand);
}

TEST_CASE("a .csg file named by the caller is used, and must exist", "[iv][load]") {
    const fs::path iv = write("die2.iv", kDie);
    const fs::path other = write("other.csg", "d = & pip_useCSG body_useCSG");
    const Description d = load_scene(iv, other);
    CHECK(d.csg_source == other.string());
    CHECK(d.csg_trees.at(0).nodes[0].op == CsgOp::intersect);
    const fs::path missing = dir() / "missing.csg";
    CHECK(error_of([&] { load_scene(iv, missing); }) ==
          "cannot read '" + missing.string() + "': No such file or directory");
}

TEST_CASE("useCSG objects without a .csg file are an error naming the file looked for",
          "[iv][load]") {
    const fs::path iv = write("lonely.iv", kDie);
    CHECK(error_of([&] { load_scene(iv); }) ==
          iv.string() +
              ":3:3: 'body_useCSG' is flagged useCSG but there is no .csg file (looked "
              "for '" +
              (dir() / "lonely.csg").string() + "'; --csg names another)");
}

TEST_CASE("a missing or unreadable scene file", "[iv][load]") {
    const fs::path nope = dir() / "nope.iv";
    CHECK(error_of([&] { load_scene(nope); }) ==
          "cannot read '" + nope.string() + "': No such file or directory");
    CHECK(error_of([&] { load_scene(dir()); }) ==
          "cannot read '" + dir().string() + "': it is a directory");
}

TEST_CASE("warnings reach the sink with file, line and column", "[iv][load]") {
    const fs::path iv = write("warn.iv", "#Inventor V2.1 ascii\nDEF x_difftx Cube {}\n");
    std::vector<std::string> lines;
    load_scene(iv, {}, [&](const Warning& w) { lines.push_back(format_warning(w)); });
    REQUIRE(lines.size() == 1);
    CHECK(lines[0].find(iv.string() + ":2:5: warning: unknown flag 'difftx'") == 0);
}

TEST_CASE("malformed files: one error each, with file, line, column and what was expected",
          "[iv][load]") {
    struct Case {
        const char* what;
        std::string text;
        std::string message; ///< after "PATH:"
    };
    const std::string h = "#Inventor V2.1 ascii\n";
    const std::vector<Case> cases = {
        {"0-byte file", "",
         "1:1: empty file: expected the header '#Inventor V2.1 ascii' on line 1"},
        {"binary file", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16),
         "1:1: a binary file, not an Open Inventor ASCII scene (expected the header '#Inventor "
         "V2.1 ascii')"},
        {"binary Inventor", "#Inventor V2.1 binary\n\xff\xfe",
         "1:1: binary Open Inventor file: pips reads the ASCII format only (convert it with "
         "'ivcat', which writes ASCII)"},
        {"truncated", h + "Separator {\n  Coordinate3 { point [ 0 0 0, 1 0",
         "3:35: expected number 3 of 3 of a value in Coordinate3 point (the '[' at 3:23 is not "
         "closed), found end of file"},
        {"truncated after a node", h + "Separator { Cube {}",
         "2:20: unexpected end of file: expected '}' to close the Separator at 2:1"},
        {"unknown node", h + "Separator { Cone {} }",
         "2:13: unknown node or field 'Cone' in Separator (did you mean 'Cube'?)"},
        {"unknown field", h + "Sphere { radios 2 }",
         "2:10: unknown field 'radios' of Sphere (did you mean 'radius'?); its fields are "
         "radius"},
        {"bad value", h + "ShapeHints { vertexOrdering SIDEWAYS }",
         "2:29: bad value 'SIDEWAYS' for ShapeHints vertexOrdering: expected one of "
         "UNKNOWN_ORDERING, CLOCKWISE, COUNTERCLOCKWISE"},
        {"extra brace", h + "Cube {} }", "2:9: unexpected '}': no node is open here"},
        {"unbalanced bracket", h + "Coordinate3 { point 0 0 0 ] }",
         "2:27: expected a field name or '}' in Coordinate3, found ']'"},
        {"out-of-range index",
         h + "Coordinate3 { point [ 0 0 0, 1 0 0, 0 1 0 ] }\nIndexedFaceSet { coordIndex [ 0, "
             "1, 3 ] }",
         "3:29: coordIndex[2] = 3 is out of range: the Coordinate3 at 2:1 has 3 points (0..2)"},
        {"undefined USE", h + "Separator { USE card }",
         "2:17: USE of undefined name 'card' (a DEF must come before its USE, outside the node "
         "it names)"},
        {"NaN", h + "Translation { translation nan 0 0 }",
         "2:27: expected a number of Translation translation, found 'nan': NaN and infinity are "
         "not valid scene values"},
        {"infinity", h + "Cube { width -inf }",
         "2:14: expected a number of Cube width, found '-inf': NaN and infinity are not valid "
         "scene values"},
        {"overflow", h + "Cube { width 1e40 }",
         "2:14: number '1e40' overflows a float (largest 3.4e38) in a number of Cube width"},
        {"100000 braces", h + "Separator " + std::string(100000, '{'),
         "2:12: expected a field name, a child node or '}' in Separator, found '{'"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        INFO(c.what);
        const fs::path p = write("bad" + std::to_string(i) + ".iv", c.text);
        CHECK(error_of([&] { load_scene(p); }) == p.string() + ":" + c.message);
    }
}

TEST_CASE("malformed .csg files", "[iv][load]") {
    const fs::path iv = write("card.iv", kDie);
    struct Case {
        const char* what;
        std::string text;
        std::string message;
    };
    const std::vector<Case> cases = {
        {"missing tree name", "- body_useCSG pip_useCSG",
         "1:1: missing tree name: expected 'NAME = EXPRESSION', found '-'"},
        {"missing operand", "die = - body_useCSG",
         "1:20: missing operand: the '-' at 1:7 needs two, found the end of the file"},
        {"unknown name", "die = - body_useCSG pips_useCSG",
         "1:21: unknown name 'pips_useCSG': neither a useCSG object of " + iv.string() +
             " nor a tree of this file (did you mean 'pip_useCSG'?)"},
        {"a cycle", "a = + b body_useCSG\nb = - a pip_useCSG",
         "2:7: cycle in the CSG trees: a -> "
         "b -> a"},
        {"a name in two trees", "a = + body_useCSG pip_useCSG\nb = - pip_useCSG body_useCSG",
         "2:7: 'pip_useCSG' is already an operand at 1:19: each object or tree enters the CSG "
         "trees once"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        INFO(c.what);
        const fs::path csg = write("bad" + std::to_string(i) + ".csg", c.text);
        CHECK(error_of([&] { load_scene(iv, csg); }) == csg.string() + ":" + c.message);
    }
    const fs::path unused = write("unused.csg", "d = body_useCSG");
    CHECK(error_of([&] { load_scene(iv, unused); }) ==
          iv.string() + ":5:3: 'pip_useCSG' is flagged useCSG but no tree in " + unused.string() +
              " uses it");
}
