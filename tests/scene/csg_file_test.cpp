// scene/csg_file.h: the prefix-tree grammar, name resolution and every error with its place.

#include "scene/csg_file.h"
#include "tests/support/scene_text.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::scene;
using pips::test::error_of;

namespace {

/// A scene with the useCSG shapes a (sphere), b (cube), c (cylinder), d (sphere), the mesh m,
/// and a cube 'box' without the flag.
Description operands() {
    return test::read_scene(R"(
DEF a_useCSG Sphere {}
DEF b_useCSG Cube {}
DEF c_useCSG Cylinder {}
DEF d_useCSG Sphere {}
DEF m_useCSG Separator { Coordinate3 { point [ 0 0 0, 1 0 0, 0 1 0 ] } FaceSet {} }
DEF box Cube {}
)");
}

CsgFile parse(const std::string& text) {
    return parse_csg(text, "t.csg");
}

std::string csg_error(const std::string& text, Description scene = operands()) {
    return error_of([&] { apply_csg(parse(text), scene); });
}

/// The tree in prefix notation with operand indices, for comparisons: "- s0 + s1 m0".
std::string prefix(const CsgTree& t, int node = 0) {
    const CsgNode& n = t.nodes[std::size_t(node)];
    switch (n.op) {
    case CsgOp::leaf:
        return std::string(n.operand.kind == ShapeRef::Kind::mesh ? "m" : "s")
            .append(std::to_string(n.operand.index));
    case CsgOp::unite:
        return "+ " + prefix(t, n.left) + " " + prefix(t, n.right);
    case CsgOp::subtract:
        return "- " + prefix(t, n.left) + " " + prefix(t, n.right);
    case CsgOp::intersect:
        return "& " + prefix(t, n.left) + " " + prefix(t, n.right);
    }
    return "?";
}

} // namespace

TEST_CASE("the grammar: named trees of prefix expressions", "[iv][csg]") {
    const CsgFile f = parse("# a comment\nx = - a_useCSG + b_useCSG c_useCSG\ny=&d_useCSG "
                            "m_useCSG\nsingle = x\n");
    REQUIRE(f.trees.size() == 3);
    CHECK(f.trees[0].name == "x");
    CHECK(f.trees[0].pos.line == 2);
    CHECK(f.trees[1].name == "y");
    const CsgExpr& root = f.nodes[std::size_t(f.trees[0].root)];
    CHECK(root.op == CsgOp::subtract);
    CHECK(root.pos.column == 5);
    CHECK(f.nodes[std::size_t(root.left)].name == "a_useCSG");
    CHECK(f.nodes[std::size_t(root.right)].op == CsgOp::unite);
    CHECK(f.nodes[std::size_t(f.trees[2].root)].name == "x");
}

TEST_CASE("trees resolve to the scene's useCSG shapes; used trees are inlined", "[iv][csg]") {
    Description d = operands();
    apply_csg(parse("x = - a_useCSG + b_useCSG c_useCSG\ntop = & x m_useCSG\nother = d_useCSG"), d);
    CHECK(d.csg_source == "t.csg");
    REQUIRE(d.csg_trees.size() == 2);
    CHECK(d.csg_trees[0].name == "top");
    CHECK(prefix(d.csg_trees[0]) == "& - s0 + s1 s2 m0");
    CHECK(d.csg_trees[0].nodes.size() == 7);
    CHECK(d.csg_trees[0].pos.line == 2);
    CHECK(d.csg_trees[1].name == "other");
    CHECK(prefix(d.csg_trees[1]) == "s3");
}

TEST_CASE("syntax errors: missing tree name, '=', operands; stray characters", "[iv][csg]") {
    CHECK(error_of([] { parse("+ a b"); }) ==
          "t.csg:1:1: missing tree name: expected 'NAME = EXPRESSION', found '+'");
    CHECK(error_of([] { parse("= a"); }) ==
          "t.csg:1:1: missing tree name: expected 'NAME = EXPRESSION', found '='");
    CHECK(error_of([] { parse("x + a b"); }) ==
          "t.csg:1:3: expected '=' after the tree name 'x', found '+'");
    CHECK(error_of([] { parse("x"); }) ==
          "t.csg:1:2: expected '=' after the tree name 'x', found the end of the file");
    CHECK(error_of([] { parse("x = + a"); }) ==
          "t.csg:1:8: missing operand: the '+' at 1:5 needs two, found the end of the file");
    CHECK(error_of([] { parse("x = - a\ny = b"); }) ==
          "t.csg:2:1: missing operand: the '-' at 1:5 needs two, found the start of tree 'y'");
    CHECK(error_of([] { parse("x =\ny = b"); }) ==
          "t.csg:2:1: missing expression for tree 'x' (defined at 1:1): found the start of tree "
          "'y'");
    CHECK(error_of([] { parse("x = & a = b"); }) ==
          "t.csg:1:7: missing operand: the '&' at 1:5 needs two, found the start of tree 'a'");
    CHECK(error_of([] { parse("x = & a b\n+ c d"); }) ==
          "t.csg:2:1: missing tree name: expected 'NAME = EXPRESSION', found '+'");
    CHECK(error_of([] { parse("x = + ="); }) ==
          "t.csg:1:7: missing operand: the '+' at 1:5 needs two, found '='");
    CHECK(error_of([] { parse("x = + a b.c"); }) ==
          "t.csg:1:10: unexpected character '.': a .csg file has tree definitions 'NAME = "
          "EXPRESSION' with the operators + - & and DEF names");
}

TEST_CASE("name errors: unknown, not useCSG, used twice, defined twice", "[iv][csg]") {
    CHECK(csg_error("x = + a_useCSG nope") ==
          "t.csg:1:16: unknown name 'nope': neither a useCSG object of t.iv nor a tree of this "
          "file");
    CHECK(csg_error("x = + a_useCSG b_usecsg") ==
          "t.csg:1:16: unknown name 'b_usecsg': neither a useCSG object of t.iv nor a tree of "
          "this file (did you mean 'b_useCSG'?)");
    CHECK(csg_error("x = + a_useCSG box") ==
          "t.csg:1:16: 'box' (t.iv:8:1) is not flagged useCSG: add _useCSG to its DEF name");
    CHECK(csg_error("x = + a_useCSG b_useCSG\ny = - c_useCSG a_useCSG") ==
          "t.csg:2:16: 'a_useCSG' is already an operand at 1:7: each object or tree enters the "
          "CSG trees once");
    CHECK(csg_error("x = + a_useCSG a_useCSG") ==
          "t.csg:1:16: 'a_useCSG' is already an operand at 1:7: each object or tree enters the "
          "CSG trees once");
    CHECK(csg_error("x = a_useCSG\nx = b_useCSG") ==
          "t.csg:2:1: tree 'x' is already defined at 1:1");
    CHECK(csg_error("a_useCSG = b_useCSG") ==
          "t.csg:1:1: tree name 'a_useCSG' is also the DEF name of a useCSG object in t.iv: give "
          "the tree its own name");
}

TEST_CASE("cycles of trees are errors", "[iv][csg]") {
    CHECK(csg_error("x = + y a_useCSG\ny = - b_useCSG x\n") ==
          "t.csg:2:16: cycle in the CSG trees: x -> y -> x");
    CHECK(csg_error("x = x") == "t.csg:1:5: cycle in the CSG trees: x -> x");
}

TEST_CASE("every useCSG object must be used, by exactly one shape", "[iv][csg]") {
    CHECK(csg_error("x = + a_useCSG b_useCSG") ==
          "t.iv:5:1: 'c_useCSG' is flagged useCSG but no tree in t.csg uses it");
    Description twin = test::read_scene("DEF t_useCSG Sphere {} USE t_useCSG");
    CHECK(csg_error("x = t_useCSG", twin) ==
          "t.iv:2:1: 't_useCSG' names 2 shapes (the first at 2:1), but the CSG operand at "
          "t.csg:1:5 must be one shape: give each its own DEF name");
    const Description flagged = test::read_scene("DEF a_useCSG Sphere {}");
    CHECK(error_of([&] { require_no_csg_operands(flagged, "'t.csg'"); }) ==
          "t.iv:2:1: 'a_useCSG' is flagged useCSG but there is no .csg file (looked for 't.csg')");
    CHECK_NOTHROW(require_no_csg_operands(test::read_scene("Sphere {}"), "'t.csg'"));
}

TEST_CASE("on error the scene is left unchanged", "[iv][csg]") {
    Description d = operands();
    CHECK_THROWS_AS(apply_csg(parse("x = + a_useCSG b_useCSG\ny = nope"), d), Error);
    CHECK(d.csg_trees.empty());
    CHECK(d.csg_source.empty());
}

TEST_CASE("deep trees are errors, not stack overflows", "[iv][csg]") {
    std::string deep = "x = ";
    for (int i = 0; i < 5000; ++i) deep += "+ ";
    CHECK(error_of([&] { parse(deep); }) ==
          "t.csg:1:2005: CSG tree 'x' is deeper than 1000 levels");
    // Within the limit in the file, beyond it once inlined.
    ReadLimits limits;
    limits.max_depth = 3;
    Description d = operands();
    const CsgFile f = parse_csg("x = + a_useCSG + b_useCSG c_useCSG\ny = - x + d_useCSG m_useCSG",
                                "t.csg", limits);
    CHECK(error_of([&] { apply_csg(f, d, limits); }) ==
          "t.csg:2:1: CSG tree 'y' is deeper than 3 levels with the trees it uses inlined");
}
