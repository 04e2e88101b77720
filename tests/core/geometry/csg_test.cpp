// core/geometry/csg.h: the scalar span evaluator against point membership, and the hard cases of
// docs/csg.md (coincident faces, tangent spheres, surface operands, rays from inside).

#include <cmath>
#include <random>
#include <vector>

#include "core/geometry/csg.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::csg;

namespace {

/// The axis-aligned box [lo, hi] as 12 outward-wound triangles.
std::vector<TriangleInput> box_mesh(const Vec3& lo, const Vec3& hi) {
    std::vector<TriangleInput> t;
    auto corner = [&](int i) {
        return Vec3{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
    };
    // Each face as four corners in counter-clockwise order seen from outside.
    const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& f : faces) {
        t.push_back({corner(f[0]), corner(f[1]), corner(f[2])});
        t.push_back({corner(f[0]), corner(f[2]), corner(f[3])});
    }
    return t;
}

SphereInput sphere_at(const Vec3& c, float r) {
    return {Affine::translate(c), r};
}
BoxInput box_at(const Vec3& c, const Vec3& size) {
    return {Affine::translate(c), size};
}

/// All boundaries along the ray, nearest first, found by repeated closest-hit queries.
std::vector<CsgHit> all_hits(const Tree& tree, Ray ray) {
    std::vector<CsgHit> out;
    for (int i = 0; i < 1000; ++i) {
        const CsgHit h = intersect1(tree, ray);
        if (!h.hit) break;
        out.push_back(h);
        ray.tmin = h.at.t;
    }
    return out;
}

/// Distance-like value of p from the surface of an analytic leaf (rigid placements only): its
/// magnitude is at most the true distance.
float surface_distance(const Leaf& l, const Vec3& p) {
    const Vec3 q = l.world_to_object.point(p);
    switch (l.kind) {
    case LeafKind::sphere:
        return std::fabs(length(q) - l.radius);
    case LeafKind::cylinder: {
        const float side = std::sqrt(q.x * q.x + q.z * q.z) - l.radius;
        const float cap = std::fabs(q.y) - 0.5f * l.height;
        return std::fabs(std::max(side, cap));
    }
    default: {
        const Vec3 d = abs(q) - l.half_size;
        return std::fabs(std::max(d.x, std::max(d.y, d.z)));
    }
    }
}

/// A random tree of `leaves` analytic solids in [-1, 1]^3 under random operators.
Tree random_tree(std::mt19937& rng, int leaves) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), size(0.3f, 1.0f), angle(0.0f, 6.3f);
    std::uniform_int_distribution<int> kind(0, 2), op(0, 2);
    Tree tree;
    auto make_leaf = [&] {
        const Affine place = Affine::translate({u(rng), u(rng), u(rng)}) *
                             Affine::rotate({u(rng), u(rng), u(rng) + 2.0f}, angle(rng));
        switch (kind(rng)) {
        case 0:
            return tree.sphere({place, size(rng)});
        case 1:
            return tree.cylinder({place, size(rng), 2.0f * size(rng)});
        default:
            return tree.box({place, {2 * size(rng), 2 * size(rng), 2 * size(rng)}});
        }
    };
    std::vector<std::int32_t> pool;
    for (int i = 0; i < leaves; ++i) pool.push_back(make_leaf());
    while (pool.size() > 1) {
        std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
        const std::size_t i = pick(rng);
        const std::int32_t a = pool[i];
        pool.erase(pool.begin() + std::ptrdiff_t(i));
        const std::size_t j = std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng);
        const std::int32_t b = pool[j];
        const int o = op(rng);
        pool[j] = o == 0 ? tree.unite(a, b) : o == 1 ? tree.subtract(a, b) : tree.intersect(a, b);
    }
    return tree;
}

} // namespace

TEST_CASE("csg: point membership equals the parity of span boundaries", "[geometry][csg]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.5f, 1.5f), n(-1.0f, 1.0f);
    int compared = 0, inside_count = 0;
    for (int trial = 0; trial < 250; ++trial) {
        const Tree tree = random_tree(rng, 2 + trial % 7);
        for (int k = 0; k < 500; ++k) {
            Vec3 d{n(rng), n(rng), n(rng)};
            if (length(d) < 0.1f) d = {0.3f, 0.5f, 0.7f};
            const Vec3 p0{u(rng), u(rng), u(rng)};
            const Ray ray{p0 - d * 3.0f, d, -kInf, kInf};
            const Vec3 p = ray.at(3.0f);
            bool near = false;
            for (const Leaf& l : tree.leaves()) near = near || surface_distance(l, p) < 1e-3f;
            if (near) continue;
            const Spans s = evaluate(tree, tree.root(), ray);
            int before = 0;
            for (const Span& sp : s.spans) {
                REQUIRE(sp.in.t < sp.out.t);
                before += (sp.in.t <= 3.0f) + (sp.out.t <= 3.0f);
            }
            for (std::size_t i = 1; i < s.spans.size(); ++i)
                REQUIRE(s.spans[i - 1].out.t < s.spans[i].in.t);
            const bool member = contains(tree, tree.root(), p);
            REQUIRE(member == (before % 2 == 1));
            REQUIRE(member == inside(s.spans, 3.0f));
            ++compared;
            inside_count += member;
        }
    }
    CHECK(compared > 100000);
    // Both classes are well represented.
    CHECK(inside_count > compared / 20);
    CHECK(inside_count < compared - compared / 20);
}

TEST_CASE("csg: rounded card corner, a quad clipped by a sphere", "[geometry][csg]") {
    const std::vector<TriangleInput> quad = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}},
                                             {{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
    const Vec3 c{0.5f, 0.5f, 0.0f};
    const float r = 0.3f;
    Tree kept, cut, both;
    {
        const std::int32_t lhs = kept.surface(quad);
        const std::int32_t rhs = kept.sphere(sphere_at(c, r));
        kept.intersect(lhs, rhs);
    }
    {
        const std::int32_t lhs = cut.surface(quad);
        const std::int32_t rhs = cut.sphere(sphere_at(c, r));
        cut.subtract(lhs, rhs);
    }
    {
        const std::int32_t lhs = both.surface(quad);
        const std::int32_t rhs = both.sphere(sphere_at(c, r));
        both.unite(lhs, rhs);
    }
    int inside_hits = 0, outside_hits = 0;
    for (int i = 0; i <= 40; ++i) {
        for (int j = 0; j <= 40; ++j) {
            const float x = -0.1f + 1.2f * float(i) / 40, y = -0.1f + 1.2f * float(j) / 40;
            const float d2 = (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y);
            if (std::fabs(std::sqrt(d2) - r) < 1e-3f) continue;
            const bool on_card = x > 0 && x < 1 && y > 0 && y < 1;
            const bool in_disc = d2 < r * r;
            const Ray down{{x, y, 1.0f}, {0, 0, -1}, 0.0f, kInf};
            const CsgHit k = intersect1(kept, down);
            REQUIRE(k.hit == in_disc);
            if (k.hit) {
                ++inside_hits;
                CHECK(k.at.t == Approx(1.0f));
                CHECK(k.at.leaf == 0);
                if (x != y) CHECK(k.at.prim == ((x > y) ? 0 : 1));
                CHECK(k.at.n.z == 1.0f);
            }
            const CsgHit o = intersect1(cut, down);
            REQUIRE(o.hit == (on_card && !in_disc));
            if (o.hit) {
                ++outside_hits;
                CHECK(o.at.t == Approx(1.0f));
            }
            // The union shows the sphere above the card's disc, the card elsewhere.
            const CsgHit u = intersect1(both, down);
            REQUIRE(u.hit == (on_card || in_disc));
            if (in_disc) {
                CHECK(u.at.leaf == 1);
                CHECK(u.at.t == Approx(1.0f - std::sqrt(r * r - d2)).margin(1e-5));
                CHECK(u.at.n.z > 0.0f);
                // Below the card inside the sphere there is only the sphere's exit: the card's
                // part inside the sphere is interior.
                const std::vector<CsgHit> all = all_hits(both, down);
                CHECK(all.size() == 2);
            }
        }
    }
    CHECK(inside_hits > 100);
    CHECK(outside_hits > 500);
}

TEST_CASE("csg: a cube minus a cube sharing a face leaves no sliver", "[geometry][csg]") {
    // A = [-1, 1]^3, B = [0, 1] x [-0.5, 0.5]^2: they share the face x = 1 where B is.
    Tree tree;
    {
        const std::int32_t lhs = tree.box(box_at({0, 0, 0}, {2, 2, 2}));
        const std::int32_t rhs = tree.box(box_at({0.5f, 0, 0}, {1, 1, 1}));
        tree.subtract(lhs, rhs);
    }
    // From +x: the shared face is not a boundary; the first hit is B's far face at x = 0,
    // reported with B's normal flipped out of the result (+x).
    const CsgHit h = intersect1(tree, Ray{{5, 0, 0}, {-1, 0, 0}, 0, kInf});
    REQUIRE(h.hit);
    CHECK(h.at.t == 5.0f);
    CHECK(h.at.leaf == 1);
    CHECK(h.at.n.x == 1.0f);
    // From -x: A's face, then B's near face (x = 0, normal +x), then nothing at x = 1.
    const std::vector<CsgHit> all = all_hits(tree, Ray{{-5, 0, 0}, {1, 0, 0}, 0, kInf});
    REQUIRE(all.size() == 2);
    CHECK(all[0].at.t == 4.0f);
    CHECK(all[0].at.n.x == -1.0f);
    CHECK(all[0].at.leaf == 0);
    CHECK(all[1].at.t == 5.0f);
    CHECK(all[1].at.n.x == 1.0f);
    CHECK(all[1].at.leaf == 1);
    CHECK_FALSE(occluded1(tree, Ray{{-5, 0, 0}, {1, 0, 0}, 5.5f, kInf}));

    // Two cubes sharing a face: their union is one volume, their intersection is empty.
    Tree joined, met;
    {
        const std::int32_t lhs = joined.box(box_at({0, 0, 0}, {2, 2, 2}));
        const std::int32_t rhs = joined.box(box_at({2, 0, 0}, {2, 2, 2}));
        joined.unite(lhs, rhs);
    }
    {
        const std::int32_t lhs = met.box(box_at({0, 0, 0}, {2, 2, 2}));
        const std::int32_t rhs = met.box(box_at({2, 0, 0}, {2, 2, 2}));
        met.intersect(lhs, rhs);
    }
    const std::vector<CsgHit> j = all_hits(joined, Ray{{-5, 0, 0}, {1, 0, 0}, 0, kInf});
    REQUIRE(j.size() == 2);
    CHECK(j[0].at.t == 4.0f);
    CHECK(j[1].at.t == 8.0f);
    CHECK_FALSE(occluded1(joined, Ray{{-5, 0, 0}, {1, 0, 0}, 4.5f, 7.5f}));
    CHECK_FALSE(intersect1(met, Ray{{-5, 0, 0}, {1, 0, 0}, 0, kInf}).hit);
    CHECK_FALSE(intersect1(met, Ray{{1, 0, 5}, {0, 0, -1}, 0, kInf}).hit);
    // The same with a closed mesh for A: the same boundaries.
    Tree meshed;
    {
        const std::int32_t lhs = meshed.mesh(box_mesh({-1, -1, -1}, {1, 1, 1}));
        const std::int32_t rhs = meshed.box(box_at({0.5f, 0, 0}, {1, 1, 1}));
        meshed.subtract(lhs, rhs);
    }
    const std::vector<CsgHit> m = all_hits(meshed, Ray{{-5, 0.1f, 0.2f}, {1, 0, 0}, 0, kInf});
    REQUIRE(m.size() == 2);
    CHECK(m[0].at.t == 4.0f);
    CHECK(m[0].at.leaf == 0);
    CHECK(m[0].at.n.x == -1.0f);
    CHECK(m[1].at.t == 5.0f);
    CHECK(m[1].at.leaf == 1);
}

TEST_CASE("csg: tangent spheres", "[geometry][csg]") {
    const SphereInput a = sphere_at({-1, 0, 0}, 1.0f), b = sphere_at({1, 0, 0}, 1.0f);
    Tree u, i, d;
    {
        const std::int32_t lhs = u.sphere(a);
        const std::int32_t rhs = u.sphere(b);
        u.unite(lhs, rhs);
    }
    {
        const std::int32_t lhs = i.sphere(a);
        const std::int32_t rhs = i.sphere(b);
        i.intersect(lhs, rhs);
    }
    {
        const std::int32_t lhs = d.sphere(a);
        const std::int32_t rhs = d.sphere(b);
        d.subtract(lhs, rhs);
    }
    const Ray along{{-5, 0, 0}, {1, 0, 0}, 0, kInf};
    const std::vector<CsgHit> hu = all_hits(u, along);
    // Through the contact point: entry, exit, or entry, contact, exit if rounding separates them.
    REQUIRE(hu.size() >= 2);
    CHECK(hu.front().at.t == Approx(3.0f));
    CHECK(hu.back().at.t == Approx(7.0f));
    CHECK(hu.size() % 2 == 0);
    // The intersection is a single point: nothing, along the axis and across it.
    CHECK_FALSE(intersect1(i, along).hit);
    CHECK_FALSE(intersect1(i, Ray{{0, 5, 0}, {0, -1, 0}, 0, kInf}).hit);
    CHECK_FALSE(occluded1(i, Ray{{0, 0, 5}, {0, 0, -1}, 0, kInf}));
    // The difference is A: its exit at the contact point has A's normal.
    const std::vector<CsgHit> hd = all_hits(d, along);
    REQUIRE(hd.size() == 2);
    CHECK(hd[1].at.t == Approx(5.0f));
    CHECK(hd[1].at.n.x == Approx(1.0f));
    CHECK(hd[1].at.leaf == 0);
}

TEST_CASE("csg: a subtracted sphere touching the surface", "[geometry][csg]") {
    // The sphere rests on the top face z = 1 of the cube, touching it at (0, 0, 1).
    Tree tree;
    {
        const std::int32_t lhs = tree.box(box_at({0, 0, 0}, {2, 2, 2}));
        const std::int32_t rhs = tree.sphere(sphere_at({0, 0, 1.5f}, 0.5f));
        tree.subtract(lhs, rhs);
    }
    for (float x : {0.0f, 0.01f, 0.1f, 0.4f}) {
        const CsgHit h = intersect1(tree, Ray{{x, 0, 5}, {0, 0, -1}, 0, kInf});
        REQUIRE(h.hit);
        CHECK(h.at.t == 4.0f);
        CHECK(h.at.leaf == 0);
        CHECK(h.at.n.z == 1.0f);
    }
}

TEST_CASE("csg: rays that start inside, in a hole and on the surface", "[geometry][csg]") {
    Tree tree;
    {
        const std::int32_t lhs = tree.box(box_at({0, 0, 0}, {2, 2, 2}));
        const std::int32_t rhs = tree.sphere(sphere_at({0, 0, 0}, 0.5f));
        tree.subtract(lhs, rhs);
    }
    // Inside the solid part: the hole's surface, normal into the hole.
    CsgHit h = intersect1(tree, Ray{{-0.75f, 0, 0}, {1, 0, 0}, 0, kInf});
    REQUIRE(h.hit);
    CHECK(h.at.t == Approx(0.25f));
    CHECK(h.at.n.x == Approx(1.0f));
    CHECK(h.at.leaf == 1);
    // Inside the hole: its far side, normal back into the hole (out of the solid).
    h = intersect1(tree, Ray{{0, 0, 0}, {1, 0, 0}, 0, kInf});
    REQUIRE(h.hit);
    CHECK(h.at.t == Approx(0.5f));
    CHECK(h.at.n.x == Approx(-1.0f));
    // On the surface, going in: the boundary at t = 0 is not in (tmin, tmax].
    h = intersect1(tree, Ray{{-1, 0, 0}, {1, 0, 0}, 0, kInf});
    REQUIRE(h.hit);
    CHECK(h.at.t == Approx(0.5f));
    // On the surface, going out: nothing.
    CHECK_FALSE(intersect1(tree, Ray{{-1, 0, 0}, {-1, 0, 0}, 0, kInf}).hit);
    CHECK_FALSE(occluded1(tree, Ray{{-1, 0, 0}, {-1, 0, 0}, 0, kInf}));
}

TEST_CASE("csg: a depth-30 tree of nested shells", "[geometry][csg]") {
    // ((((S30 - S29) + S28) - S27) + ...) over S1: shells alternate solid and empty.
    Tree tree;
    std::int32_t node = tree.sphere(sphere_at({0, 0, 0}, 30.0f));
    for (int r = 29; r >= 1; --r) {
        const std::int32_t s = tree.sphere(sphere_at({0, 0, 0}, float(r)));
        node = (r % 2 == 1) ? tree.subtract(node, s) : tree.unite(node, s);
    }
    REQUIRE(tree.nodes().size() == 59);
    CHECK(tree.depth() == 30);
    const std::vector<CsgHit> all = all_hits(tree, Ray{{-100, 0, 0}, {1, 0, 0}, 0, kInf});
    REQUIRE(all.size() == 60);
    for (int i = 0; i < 30; ++i) {
        CHECK(all[std::size_t(i)].at.t == Approx(70.0f + float(i)));
        CHECK(all[std::size_t(59 - i)].at.t == Approx(130.0f - float(i)));
        // Alternately into and out of the solid along +x.
        CHECK(all[std::size_t(i)].at.n.x == Approx(i % 2 == 0 ? -1.0f : 1.0f));
        CHECK(all[std::size_t(i)].at.leaf == i);
    }
}

TEST_CASE("csg: empty results and missed leaves", "[geometry][csg]") {
    Tree disjoint;
    {
        const std::int32_t lhs = disjoint.sphere(sphere_at({-3, 0, 0}, 1.0f));
        const std::int32_t rhs = disjoint.sphere(sphere_at({3, 0, 0}, 1.0f));
        disjoint.intersect(lhs, rhs);
    }
    CHECK(disjoint.bounds().is_empty());
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-5.0f, 5.0f);
    for (int k = 0; k < 2000; ++k) {
        const Ray r{{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, 0.0f, kInf};
        REQUIRE_FALSE(intersect1(disjoint, r).hit);
        REQUIRE_FALSE(occluded1(disjoint, r));
    }
    Tree tree;
    {
        const std::int32_t ball = tree.sphere(sphere_at({0, 0, 0}, 1.0f));
        const std::int32_t lhs = tree.unite(ball, tree.box(box_at({2, 0, 0}, {1, 1, 1})));
        const std::int32_t rhs = tree.cylinder({Affine::translate({0, 0, 0}), 0.5f, 3.0f});
        tree.subtract(lhs, rhs);
    }
    const Ray away{{0, 10, 0}, {1, 0, 0}, 0, kInf};
    CHECK(evaluate(tree, tree.root(), away).spans.empty());
    CHECK_FALSE(intersect1(tree, away).hit);
    // Hits behind the ray's interval are not reported either.
    CHECK_FALSE(intersect1(tree, Ray{{10, 0, 0}, {1, 0, 0}, 0, kInf}).hit);
    CHECK_FALSE(intersect1(tree, Ray{{-10, 0, 0}, {1, 0, 0}, 0, 5.0f}).hit);
    CHECK(intersect1(tree, Ray{{-10, 0, 0}, {1, 0, 0}, 0, 9.5f}).hit);
    Tree none;
    CHECK_FALSE(intersect1(none, away).hit);
}

TEST_CASE("csg: any-hit through a subtracted hole", "[geometry][csg]") {
    // A cube with a cylindrical hole along z, longer than the cube: the box's faces and the
    // cylinder's caps are leaf boundaries the shadow ray crosses, none of them the result's.
    Tree tree;
    const CylinderInput hole{Affine::rotate({1, 0, 0}, 1.5707964f), 0.5f, 4.0f};
    {
        const std::int32_t lhs = tree.box(box_at({0, 0, 0}, {2, 2, 2}));
        const std::int32_t rhs = tree.cylinder(hole);
        tree.subtract(lhs, rhs);
    }
    CHECK_FALSE(occluded1(tree, Ray{{0, 0, -5}, {0, 0, 1}, 0, 10.0f}));
    CHECK_FALSE(occluded1(tree, Ray{{0.2f, -0.1f, -5}, {0, 0, 1}, 0, 10.0f}));
    CHECK_FALSE(intersect1(tree, Ray{{0, 0, -5}, {0, 0, 1}, 0, kInf}).hit);
    CHECK(occluded1(tree, Ray{{0.75f, 0, -5}, {0, 0, 1}, 0, 10.0f}));
    // A shadow ray from inside the hole sideways is blocked by the hole's wall.
    const CsgHit h = intersect1(tree, Ray{{0, 0, 0}, {1, 0, 0}, 0, kInf});
    REQUIRE(h.hit);
    CHECK(h.at.t == Approx(0.5f));
    CHECK(h.at.n.x == Approx(-1.0f));
    CHECK(h.at.leaf == 1);
}

TEST_CASE("csg: non-finite and zero rays hit nothing", "[geometry][csg]") {
    Tree tree;
    {
        const std::int32_t lhs = tree.sphere(sphere_at({0, 0, 0}, 1.0f));
        const std::int32_t rhs = tree.mesh(box_mesh({0, 0, 0}, {2, 2, 2}));
        tree.unite(lhs, rhs);
    }
    const float nan = std::nanf("");
    const Ray bad[] = {{{nan, 0, -5}, {0, 0, 1}, 0, kInf},  {{0, 0, -5}, {0, nan, 1}, 0, kInf},
                       {{0, 0, -5}, {0, 0, 1}, nan, kInf},  {{0, 0, -5}, {0, 0, 1}, 0, nan},
                       {{kInf, 0, -5}, {0, 0, 1}, 0, kInf}, {{0, 0, -5}, {0, 0, kInf}, 0, kInf},
                       {{0, 0, -5}, {0, 0, 0}, 0, kInf},    {{0, 0, -5}, {0, 0, 1}, -kInf, kInf}};
    for (const Ray& r : bad) {
        CHECK_FALSE(intersect1(tree, r).hit);
        CHECK_FALSE(occluded1(tree, r));
    }
    CHECK(intersect1(tree, Ray{{0, 0, -5}, {0, 0, 1}, 0, kInf}).hit);
}
