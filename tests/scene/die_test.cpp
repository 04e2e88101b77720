// scene/die.h: the die as one CSG tree; rays at each face count its pips, rays at an edge and
// a corner find them rounded.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <vector>

#include <unistd.h>

#include "core/error.h"
#include "scene/compile.h"
#include "scene/die.h"
#include "scene/iv_write.h"
#include "scene/load.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;
namespace pips::scene {

namespace {

int tree_depth(const CsgTree& t, int node = 0) {
    const CsgNode& n = t.nodes[std::size_t(node)];
    if (n.op == CsgOp::leaf) return 1;
    return 1 + std::max(tree_depth(t, n.left), tree_depth(t, n.right));
}

/// Pips seen on the face with outward normal n: rays straight at the face on a grid, the hits
/// with the pip material grouped into 4-connected regions.
int count_pips(const World& w, int pip_material, const Vec3& n, float half) {
    // Two axes across the face.
    const Vec3 a = std::fabs(n.x) > 0.5f ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
    const Vec3 b = cross(n, a);
    const int steps = 161;
    std::vector<int> pip(std::size_t(steps * steps), 0);
    for (int i = 0; i < steps; ++i)
        for (int j = 0; j < steps; ++j) {
            const float u = -half + 2 * half * float(i) / float(steps - 1);
            const float v = -half + 2 * half * float(j) / float(steps - 1);
            const Vec3 o = n * 5.0f + a * u + b * v;
            const Hit h = w.geometry.intersect1(Ray{o, -n, 0.0f, kInf});
            if (h.prim >= 0 && w.material_of(h) == pip_material)
                pip[std::size_t(i * steps + j)] = 1;
        }
    int regions = 0;
    std::vector<int> stack;
    for (int start = 0; start < steps * steps; ++start) {
        if (pip[std::size_t(start)] != 1) continue;
        ++regions;
        stack.push_back(start);
        pip[std::size_t(start)] = 2;
        while (!stack.empty()) {
            const int c = stack.back();
            stack.pop_back();
            const int i = c / steps, j = c % steps;
            for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
                const int ni = i + di, nj = j + dj;
                if (ni < 0 || nj < 0 || ni >= steps || nj >= steps) continue;
                int& m = pip[std::size_t(ni * steps + nj)];
                if (m == 1) {
                    m = 2;
                    stack.push_back(ni * steps + nj);
                }
            }
        }
    }
    return regions;
}

} // namespace

TEST_CASE("the die is one tree of cube, prisms, cylinders, spheres and pips", "[die]") {
    Description d;
    const DieParts p = add_die(d, {});
    REQUIRE(d.csg_trees.size() == 1);
    const CsgTree& t = d.csg_trees[p.tree];
    CHECK(p.leaves == 1 + 12 + 12 + 8 + 21);
    CHECK(int(d.shapes.size()) == p.leaves);
    CHECK(t.nodes.size() == std::size_t(2 * p.leaves - 1));
    int leaves = 0;
    for (const CsgNode& n : t.nodes) leaves += n.op == CsgOp::leaf;
    CHECK(leaves == p.leaves);
    // - (+ (- cube U12) (+ U12 U8)) U21, each union balanced: the prisms and cylinders end at
    // depth 4 + 4.
    CHECK(tree_depth(t) == 8);
    CHECK(t.nodes[0].op == CsgOp::subtract);
    for (const Shape& s : d.shapes) CHECK(s.csg_operand);
    CHECK(d.materials[p.body_material].transparency == Approx(0.8f));
    CHECK(d.materials[p.body_material].index_of_refraction == 1.5f);
    CHECK(d.materials[p.body_material].name.find("ior1p5") != std::string::npos);
}

TEST_CASE("each face of the die shows its pips; opposite faces sum to 7", "[die]") {
    Description d;
    DieOptions o;
    const DieParts p = add_die(d, o);
    const World w = compile_scene(d);
    int counted[7] = {};
    for (int value = 1; value <= 6; ++value) {
        counted[value] = count_pips(w, int(p.pip_material), die_face_normal(value), 0.6f);
        INFO("face " << value);
        CHECK(counted[value] == value);
    }
    for (int value = 1; value <= 3; ++value) {
        CHECK(counted[value] + counted[7 - value] == 7);
        const Vec3 a = die_face_normal(value), b = die_face_normal(7 - value);
        CHECK(dot(a, b) == -1.0f);
    }
    // The middle of face 1 is a dimple: hit below the face, with the pip's material; beside the
    // pips the face is flat plastic at size / 2.
    const Hit pip = w.geometry.intersect1(Ray{{0, 0, 5}, {0, 0, -1}, 0.0f, kInf});
    REQUIRE(pip.prim >= 0);
    CHECK(w.material_of(pip) == int(p.pip_material));
    CHECK(5 - pip.t == Approx(0.8f - o.pip_depth).margin(1e-4));
    const Hit flat = w.geometry.intersect1(Ray{{0.3f, 0.3f, 5}, {0, 0, -1}, 0.0f, kInf});
    REQUIRE(flat.prim >= 0);
    CHECK(w.material_of(flat) == int(p.body_material));
    CHECK(5 - flat.t == Approx(0.8f).margin(1e-4));
    CHECK(flat.ng.z == Approx(1.0f).margin(1e-4));
}

TEST_CASE("the die's edges and corners are rounded", "[die]") {
    Description d;
    DieOptions o;
    add_die(d, o);
    const World w = compile_scene(d);
    const float h = 0.5f * o.size, re = o.edge_radius;
    // At the middle of the edge along x at y = z = +h, diagonally inward.
    const Vec3 dir = normalize(Vec3{0, -1, -1});
    const Hit e = w.geometry.intersect1(Ray{Vec3{0, h, h} - dir * 3.0f, dir, 0.0f, kInf});
    REQUIRE(e.prim >= 0);
    CHECK(e.ng.x == Approx(0).margin(1e-3));
    CHECK(e.ng.y == Approx(float(M_SQRT1_2)).margin(1e-3));
    CHECK(e.ng.z == Approx(float(M_SQRT1_2)).margin(1e-3));
    // The hit is on the cylinder: re from the edge's axis, not at the sharp edge.
    const Vec3 at = Vec3{0, h, h} - dir * 3.0f + dir * e.t;
    CHECK(length(Vec3{0, at.y - (h - re), at.z - (h - re)}) == Approx(re).margin(1e-4));
    // Off the middle of the edge the normal turns with the cylinder, not the faces.
    const Vec3 down{0, 0, -1};
    const Hit side = w.geometry.intersect1(Ray{Vec3{0.2f, h - 0.5f * re, 5}, down, 0.0f, kInf});
    REQUIRE(side.prim >= 0);
    CHECK(side.ng.y > 0.3f);
    CHECK(side.ng.z > 0.5f);
    // A corner, along the body diagonal.
    const Vec3 diag = normalize(Vec3{-1, -1, -1});
    const Hit c = w.geometry.intersect1(Ray{Vec3{h, h, h} - diag * 3.0f, diag, 0.0f, kInf});
    REQUIRE(c.prim >= 0);
    for (float x : {c.ng.x, c.ng.y, c.ng.z}) CHECK(x == Approx(1 / std::sqrt(3.0f)).margin(1e-3));
    const Vec3 cat = Vec3{h, h, h} - diag * 3.0f + diag * c.t;
    CHECK(length(cat - Vec3{h - re, h - re, h - re}) == Approx(re).margin(1e-4));
}

TEST_CASE("no hit on the die lies outside the rounded cube", "[die]") {
    // The rounded cube: points within edge_radius of the cube shrunk by edge_radius. Random rays
    // from all around: every hit is on or inside it (pips only cut inward), and the hits on its
    // outer skin (not in a pip) are on it.
    Description d;
    DieOptions o;
    add_die(d, o);
    const World w = compile_scene(d);
    const float h = 0.5f * o.size, re = o.edge_radius, core = h - re;
    const auto outside_by = [&](const Vec3& p) {
        const Vec3 q{std::fmax(std::fabs(p.x) - core, 0.0f), std::fmax(std::fabs(p.y) - core, 0.0f),
                     std::fmax(std::fabs(p.z) - core, 0.0f)};
        return length(q) - re; // > 0: outside the rounded cube
    };
    std::uint32_t state = 12345;
    const auto uniform = [&] {
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / float(1u << 24);
    };
    int hits = 0, on_skin = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3 from =
            normalize(Vec3{uniform() - 0.5f, uniform() - 0.5f, uniform() - 0.5f}) * 4.0f;
        const Vec3 to{(uniform() - 0.5f) * 1.8f, (uniform() - 0.5f) * 1.8f,
                      (uniform() - 0.5f) * 1.8f};
        const Ray r{from, to - from, 0.0f, kInf};
        const Hit hit = w.geometry.intersect1(r);
        if (hit.prim < 0) continue;
        ++hits;
        const float off = outside_by(r.at(hit.t));
        CHECK(off < 1e-4f);
        on_skin += std::fabs(off) < 1e-4f;
    }
    CHECK(hits > 10000);
    CHECK(on_skin > hits / 2); // most hits are on the plastic's outer surface, not in a pip
}

TEST_CASE("die options are checked; a placed die moves; it writes and reads back", "[die]") {
    Description d;
    DieOptions bad;
    bad.edge_radius = 0.9f;
    CHECK_THROWS_AS(add_die(d, bad), Error);
    bad = {};
    bad.pip_spacing = 0.55f;
    CHECK_THROWS_AS(add_die(d, bad), Error);
    bad = {};
    bad.ior = 11;
    CHECK_THROWS_AS(add_die(d, bad), Error);

    DieOptions o;
    o.placement = Affine::translate({5, 0, 0.8f});
    add_die(d, o);
    const World w = compile_scene(d);
    const Hit h = w.geometry.intersect1(Ray{{5.3f, 0.3f, 5}, {0, 0, -1}, 0.0f, kInf});
    REQUIRE(h.prim >= 0);
    CHECK(5 - h.t == Approx(1.6f).margin(1e-4));

    const fs::path dir = fs::path(PIPS_TEST_TMP) / ("die." + std::to_string(::getpid()));
    fs::create_directories(dir);
    save_scene(d, dir / "die.iv");
    const Description back = load_scene(dir / "die.iv");
    REQUIRE(back.shapes.size() == d.shapes.size());
    REQUIRE(back.csg_trees.size() == 1);
    CHECK(back.csg_trees[0].nodes.size() == d.csg_trees[0].nodes.size());
    for (std::size_t i = 0; i < d.shapes.size(); ++i) {
        CHECK(back.shapes[i].name == d.shapes[i].name);
        CHECK(back.shapes[i].radius == d.shapes[i].radius);
    }
    const World wb = compile_scene(back);
    const Hit hb = wb.geometry.intersect1(Ray{{5.3f, 0.3f, 5}, {0, 0, -1}, 0.0f, kInf});
    CHECK(hb.t == h.t);
}

} // namespace pips::scene
