// pips info FILE.iv [--csg F]: what was read, warnings on stderr, one-line errors with exit 1.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "tests/support/run_pips.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;

namespace {

using Result = pips::test::PipsResult;

fs::path dir() {
    return pips::test::scratch_dir("cli_iv");
}

Result run_pips(const std::string& args) {
    return pips::test::run_pips(dir(), args);
}

void write(const std::string& name, const std::string& text) {
    std::ofstream(dir() / name, std::ios::binary) << text;
}

int lines(const std::string& s) {
    return pips::test::line_count(s);
}

const char* kScene = R"(#Inventor V2.1 ascii
Separator {
  PerspectiveCamera { position 0 1 5 }
  PointLight { location 0 4 0 }
  DEF lamp_arealight Separator {
    Material { emissiveColor 2 2 2 }
    Coordinate3 { point [ -1 3 -1, 1 3 -1, 1 3 1, -1 3 1 ] }
    FaceSet { numVertices 4 }
  }
  Texture2 { filename "card.png" }
  DEF card_difftex_bumpmap Separator {
    Coordinate3 { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0 ] }
    IndexedFaceSet { coordIndex [ 0, 1, 2, 3 ] }
  }
  DEF body_useCSG Cube {}
  DEF hole_useCSG Sphere { radius 1.2 }
  DEF ball_ior1p5_shinny Sphere {}
}
)";

} // namespace

TEST_CASE("info on an .iv file prints counts, flags, lights, camera and bounds", "[cli][iv]") {
    write("scene.iv", kScene);
    write("scene.csg", "die = - body_useCSG hole_useCSG\n");
    const Result r = run_pips("info scene.iv");
    INFO(r.out << r.err);
    REQUIRE(r.code == 0);
    CHECK(r.out.find("scene       scene.iv\n") != std::string::npos);
    CHECK(r.out.find("csg file    scene.csg\n") != std::string::npos);
    CHECK(r.out.find("nodes       Coordinate3 2, Cube 1, FaceSet 1, IndexedFaceSet 1, Material 1, "
                     "PerspectiveCamera 1, PointLight 1, Separator 3, Sphere 2, Texture2 1; USE "
                     "0\n") != std::string::npos);
    CHECK(r.out.find("meshes      1: 2 triangles, 4 vertices; 0 with normals, 1 with texture "
                     "coordinates\n") != std::string::npos);
    CHECK(r.out.find("shapes      3: cube 1, sphere 2\n") != std::string::npos);
    CHECK(r.out.find("csg trees   1 (3 nodes; operands: 0 meshes, 2 shapes)\n") !=
          std::string::npos);
    CHECK(r.out.find("texture maps: bump 1, diffuse 1\n") != std::string::npos);
    CHECK(r.out.find("flags       arealight 1, bumpmap 1, difftex 1, ior 1, useCSG 2\n") !=
          std::string::npos);
    CHECK(r.out.find("lights      2: area 1, point 1\n") != std::string::npos);
    CHECK(r.out.find("  area        lamp_arealight corner (-1, 3, -1) edges (2, 0, 0) (0, 0, 2), "
                     "emits (2, 2, 2)\n") != std::string::npos);
    CHECK(r.out.find("camera      at (0, 1, 5) looking (0, 0, -1), up (0, 1, 0), height angle "
                     "45 deg\n") != std::string::npos);
    CHECK(r.out.find("bounds      (-1.2") != std::string::npos);
    CHECK(r.out.find("warnings    1\n") != std::string::npos);
    // The misspelt flag: one warning line on stderr, with file, line and column.
    CHECK(r.err == "scene.iv:17:7: warning: unknown flag 'shinny' in DEF name "
                   "'ball_ior1p5_shinny'; every word after the first is read as a flag (see "
                   "docs/scene-format.md)\n");
}

TEST_CASE("info --csg names the .csg file", "[cli][iv]") {
    write("scene2.iv", kScene);
    write("trees.csg", "d = & body_useCSG hole_useCSG\n");
    const Result r = run_pips("info scene2.iv --csg trees.csg");
    REQUIRE(r.code == 0);
    CHECK(r.out.find("csg file    trees.csg\n") != std::string::npos);
    // A built-in scene has no .csg file: a bad argument.
    const Result b = run_pips("info test --csg trees.csg");
    CHECK(b.code == 2);
    CHECK(lines(b.err) == 1);
}

TEST_CASE("info on a malformed file: one line on stderr and exit 1", "[cli][iv]") {
    write("bad.iv", "#Inventor V2.1 ascii\nSeparator {\n  Materail { }\n}\n");
    write("empty.iv", "");
    write("nocsg.iv", "#Inventor V2.1 ascii\nDEF x_useCSG Cube {}\n");
    // The scenes of the error cases without the misspelt flag: stderr is the error alone.
    std::string clean = kScene;
    clean.replace(clean.find("_shinny"), 7, "");
    write("badtree.iv", clean);
    write("badtree.csg", "die = - body_useCSG\n");
    write("scene3.iv", clean);
    const std::pair<const char*, const char*> cases[] = {
        {"info bad.iv", "pips: bad.iv:3:3: unknown node or field 'Materail' in Separator (did you "
                        "mean 'Material'?)\n"},
        {"info empty.iv", "pips: empty.iv:1:1: empty file: expected the header '#Inventor V2.1 "
                          "ascii' on line 1\n"},
        {"info missing.iv", "pips: cannot read 'missing.iv': No such file or directory\n"},
        {"info nocsg.iv", "pips: nocsg.iv:2:1: 'x_useCSG' is flagged useCSG but there is no .csg "
                          "file (looked for 'nocsg.csg'; --csg names another)\n"},
        {"info badtree.iv", "pips: badtree.csg:2:1: missing operand: the '-' at 1:7 needs two, "
                            "found the end of the file\n"},
        {"info scene3.iv --csg none.csg",
         "pips: cannot read 'none.csg': No such file or directory\n"},
    };
    for (const auto& [args, message] : cases) {
        const Result r = run_pips(args);
        INFO(args);
        CHECK(r.code == 1);
        CHECK(r.out.empty());
        CHECK(r.err == message);
    }
    // A name that is neither built in nor a file still lists the built-in scenes.
    const Result unknown = run_pips("info nosuchscene");
    CHECK(unknown.code == 1);
    CHECK(lines(unknown.err) == 1);
}
