// core/geometry/csg_packet.h: packets against the scalar evaluator lane by lane, with active
// masks, non-finite lanes and lists that overflow their capacity.

#include <cmath>
#include <random>
#include <vector>

#include "core/geometry/csg_die.h"
#include "core/geometry/csg_packet.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::csg;
using pips::test::PacketWidths;

namespace {

std::vector<TriangleInput> box_mesh(const Vec3& lo, const Vec3& hi) {
    std::vector<TriangleInput> t;
    auto corner = [&](int i) {
        return Vec3{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
    };
    const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& f : faces) {
        t.push_back({corner(f[0]), corner(f[1]), corner(f[2])});
        t.push_back({corner(f[0]), corner(f[2]), corner(f[3])});
    }
    return t;
}

/// Random trees over every leaf kind: analytic solids, closed box meshes and open quads.
Tree random_tree(std::mt19937& rng, int leaves) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), size(0.3f, 1.0f), angle(0.0f, 6.3f);
    std::uniform_int_distribution<int> kind(0, 4), op(0, 2);
    Tree tree;
    auto make_leaf = [&]() -> std::int32_t {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const Affine place =
            Affine::translate(c) * Affine::rotate({u(rng), u(rng), u(rng) + 2.0f}, angle(rng));
        const float s = size(rng);
        switch (kind(rng)) {
        case 0:
            return tree.sphere({place, s});
        case 1:
            return tree.cylinder({place, s, 2.0f * size(rng)});
        case 2:
            return tree.box({place, {2 * s, 2 * size(rng), 2 * size(rng)}});
        case 3:
            return tree.mesh(box_mesh(c - Vec3{s, s, s}, c + Vec3{s, s, s}));
        default: {
            const Vec3 a = c + Vec3{-s, -s, 0}, b = c + Vec3{s, -s, 0}, d = c + Vec3{s, s, 0},
                       e = c + Vec3{-s, s, 0};
            return tree.surface({{a, b, d}, {a, d, e}});
        }
        }
    };
    std::vector<std::int32_t> pool;
    for (int i = 0; i < leaves; ++i) pool.push_back(make_leaf());
    while (pool.size() > 1) {
        const std::size_t i = std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng);
        const std::int32_t a = pool[i];
        pool.erase(pool.begin() + std::ptrdiff_t(i));
        const std::size_t j = std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng);
        const std::int32_t b = pool[j];
        const int o = op(rng);
        pool[j] = o == 0 ? tree.unite(a, b) : o == 1 ? tree.subtract(a, b) : tree.intersect(a, b);
    }
    return tree;
}

template <int K>
RayK<K> pack(const Ray (&r)[16]) {
    alignas(64) float c[8][16];
    for (int l = 0; l < 16; ++l) {
        c[0][l] = r[l].org.x, c[1][l] = r[l].org.y, c[2][l] = r[l].org.z;
        c[3][l] = r[l].dir.x, c[4][l] = r[l].dir.y, c[5][l] = r[l].dir.z;
        c[6][l] = r[l].tmin, c[7][l] = r[l].tmax;
    }
    return {{load<K>(c[0]), load<K>(c[1]), load<K>(c[2])},
            {load<K>(c[3]), load<K>(c[4]), load<K>(c[5])},
            load<K>(c[6]),
            load<K>(c[7])};
}

/// Checks every lane of the packet against intersect1 / occluded1; returns the fallback lanes.
template <int K, int C>
int check_packet(const Tree& tree, const Ray (&rays)[16], std::uint32_t active_bits) {
    const RayK<K> p = pack<K>(rays);
    const vbool<K> active = lane_mask<K>(active_bits);
    const CsgHitK<K> h = intersect<K, C>(tree, p, active);
    const vbool<K> occ = occluded<K, C>(tree, p, active);
    int fallback = 0;
    for (int l = 0; l < K; ++l) {
        const bool on = (active_bits >> l) & 1;
        const CsgHit s = on ? intersect1(tree, rays[l]) : CsgHit{};
        INFO("lane " << l);
        REQUIRE(lane(h.hit, l) == s.hit);
        REQUIRE(lane(occ, l) == (on && occluded1(tree, rays[l])));
        fallback += lane(h.scalar_fallback, l);
        if (!on) REQUIRE_FALSE(lane(h.scalar_fallback, l));
        if (!s.hit) continue;
        REQUIRE(lane(h.t, l) == s.at.t);
        REQUIRE(lane(h.leaf, l) == s.at.leaf);
        REQUIRE(lane(h.prim, l) == s.at.prim);
        const Vec3 n = lane(h.n, l);
        REQUIRE(n.x == s.at.n.x);
        REQUIRE(n.y == s.at.n.y);
        REQUIRE(n.z == s.at.n.z);
    }
    return fallback;
}

} // namespace

TEMPLATE_LIST_TEST_CASE("csg packets equal the scalar evaluator lane by lane", "[geometry][csg]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    std::mt19937 rng(11 + K);
    std::uniform_real_distribution<float> u(-1.5f, 1.5f), n(-1.0f, 1.0f), far(-4.0f, 4.0f);
    int hits = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const Tree tree = random_tree(rng, 1 + trial % 8);
        for (int k = 0; k < 8; ++k) {
            Ray rays[16];
            // Coherent (shared origin, as camera rays) or incoherent, from outside or inside.
            const Vec3 o{far(rng), far(rng), far(rng)};
            for (Ray& r : rays) {
                const Vec3 target{u(rng), u(rng), u(rng)};
                const Vec3 org = (k % 2) ? o : Vec3{u(rng), u(rng), u(rng)};
                Vec3 d = (k % 2) ? target - org : Vec3{n(rng), n(rng), n(rng)};
                if (length(d) < 1e-3f) d = {0, 0, 1};
                r = {org, d, 0.0f, k % 3 == 0 ? 2.0f : kInf};
            }
            const std::uint32_t bits =
                k == 0 ? (1u << K) - 1 : std::uint32_t(rng()) & ((1u << K) - 1);
            check_packet<K, kSpanCapacity>(tree, rays, bits);
            for (int l = 0; l < K; ++l) hits += intersect1(tree, rays[l]).hit;
        }
    }
    CHECK(hits > 1000);
}

TEST_CASE("csg packet of one lane equals the scalar evaluator", "[geometry][csg]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.5f, 1.5f), n(-1.0f, 1.0f);
    for (int trial = 0; trial < 2000; ++trial) {
        const Tree tree = random_tree(rng, 1 + trial % 6);
        Ray rays[16];
        for (Ray& r : rays)
            r = {{u(rng), u(rng), u(rng)}, {n(rng), n(rng), n(rng) + 0.01f}, 0, kInf};
        check_packet<1, kSpanCapacity>(tree, rays, 1);
    }
}

TEMPLATE_LIST_TEST_CASE("csg packets: overflowing lanes fall back to the scalar path",
                        "[geometry][csg]", PacketWidths) {
    constexpr int K = TestType::value;
    // Nested shells: 30 spans along a ray through the centre, fewer off centre.
    Tree tree;
    std::int32_t node = tree.sphere({Affine::identity(), 30.0f});
    for (int r = 29; r >= 1; --r) {
        const std::int32_t s = tree.sphere({Affine::identity(), float(r)});
        node = (r % 2 == 1) ? tree.subtract(node, s) : tree.unite(node, s);
    }
    Ray rays[16];
    for (int l = 0; l < 16; ++l) {
        // Lane l passes at distance 29.5 * l / K from the centre: near the rim few shells.
        const float y = 29.5f * float(l) / float(K);
        rays[l] = {{-100, y, 0.25f}, {1, 0, 0}, 0, kInf};
    }
    const std::uint32_t all = (1u << K) - 1;
    // With 8 spans per lane the central lanes overflow, the outer ones do not.
    const int f8 = check_packet<K, 8>(tree, rays, all);
    CHECK(f8 > 0);
    CHECK(f8 < K);
    // With 2, every lane crossing more than two shells does; an active mask leaves others alone.
    const int f2 = check_packet<K, 2>(tree, rays, all);
    CHECK(f2 >= f8);
    CHECK(check_packet<K, 2>(tree, rays, 0x5u) == 2);
    // From inside, with a finite interval: t values past the first are needed too.
    for (Ray& r : rays) r.org.x = 0.0f, r.tmin = 3.0f, r.tmax = 20.0f;
    check_packet<K, 2>(tree, rays, all);
    check_packet<K, 8>(tree, rays, all);
    // A surface leaf crossing more triangles than the capacity: the points overflow.
    std::vector<TriangleInput> strips;
    for (int i = 0; i < 12; ++i) {
        const float x = float(i) * 0.1f;
        strips.push_back({{x, -1, -1}, {x, 1, -1}, {x, 0, 2}});
    }
    Tree fence;
    const std::int32_t f = fence.surface(strips);
    const std::int32_t big = fence.box({Affine::identity(), {4, 4, 4}});
    fence.intersect(f, big);
    for (int l = 0; l < 16; ++l) rays[l] = {{-5, 0.01f * float(l), 0}, {1, 0, 0}, 0, kInf};
    CHECK(check_packet<K, 8>(fence, rays, all) == K);
    CHECK(check_packet<K, 16>(fence, rays, all) == 0);
}

TEMPLATE_LIST_TEST_CASE("csg packets: non-finite lanes and the card corner", "[geometry][csg]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    Tree card;
    const std::int32_t quad =
        card.surface({{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}});
    const std::int32_t ball = card.sphere({Affine::translate({0.5f, 0.5f, 0}), 0.3f});
    card.intersect(quad, ball);
    const float nan = std::nanf("");
    Ray rays[16];
    for (int l = 0; l < 16; ++l) {
        const float x = 0.05f + 0.9f * float(l) / 15.0f;
        rays[l] = {{x, 0.5f, 1.0f}, {0, 0, -1}, 0.0f, kInf};
    }
    rays[1].org.x = nan;
    rays[2].dir = {0, 0, 0};
    rays[3].tmax = nan;
    rays[4].dir.y = kInf;
    const std::uint32_t all = (1u << K) - 1;
    CHECK(check_packet<K, kSpanCapacity>(card, rays, all) == 0);
    const CsgHitK<K> h = intersect<K>(card, pack<K>(rays), lane_mask<K>(all));
    for (int l = 1; l <= 4; ++l) CHECK_FALSE(lane(h.hit, l));
    int inside = 0;
    for (int l = 5; l < K; ++l) {
        const float dx = rays[l].org.x - 0.5f;
        if (std::fabs(std::fabs(dx) - 0.3f) < 1e-3f) continue;
        CHECK(lane(h.hit, l) == (std::fabs(dx) < 0.3f));
        inside += lane(h.hit, l);
    }
    CHECK(inside > 0);
}

TEMPLATE_LIST_TEST_CASE("csg packets: sweeps nested deeper than the packet limit run on the "
                        "scalar path",
                        "[geometry][csg]", PacketWidths) {
    constexpr int K = TestType::value;
    // A left-deep chain of 100 unions of small spheres along x: depth 100.
    Tree tree;
    std::int32_t node = tree.sphere({Affine::translate({0, 0, 0}), 0.3f});
    for (int i = 1; i < 100; ++i)
        node = tree.unite(node, tree.sphere({Affine::translate({float(i), 0, 0}), 0.3f}));
    REQUIRE(tree.depth() == 100);
    for (Culling c : {Culling::node_bounds, Culling::leaf_bounds}) {
        tree.set_culling(c);
        // Straight down onto one sphere each: the unions the ray does not reach are passed
        // through, so the packet path nests a few sweeps at most.
        Ray rays[16];
        for (int l = 0; l < 16; ++l)
            rays[l] = {{float(l) * 6.0f, 0.05f * float(l % 4), 5}, {0, 0, -1}, 0, kInf};
        CHECK(check_packet<K, kSpanCapacity>(tree, rays, (1u << K) - 1) == 0);
        // Along the chain: every sphere is reached, 99 nested sweeps, all lanes go scalar.
        for (int l = 0; l < 16; ++l)
            rays[l] = {{-5, 0.01f * float(l % 4), 0.01f * float(l / 4)}, {1, 0, 0}, 0, kInf};
        CHECK(check_packet<K, kSpanCapacity>(tree, rays, (1u << K) - 1) == K);
        CHECK(check_packet<K, kSpanCapacity>(tree, rays, 0x3u) == 2);
    }
}

namespace {

bool same_hit(const CsgHit& a, const CsgHit& b) {
    if (a.hit != b.hit) return false;
    if (!a.hit) return true;
    return a.at.t == b.at.t && a.at.leaf == b.at.leaf && a.at.prim == b.at.prim &&
           a.at.n.x == b.at.n.x && a.at.n.y == b.at.n.y && a.at.n.z == b.at.n.z;
}

/// The node-bounds evaluator of evaluate() with the ray checks of intersect1: the oracle the
/// culling modes are compared with.
CsgHit oracle(const Tree& tree, const Ray& ray) {
    if (tree.nodes().empty() || !finite_rays<1>(ray)) return {};
    CsgHit h = first_boundary(evaluate(tree, tree.root(), ray), ray.tmin, ray.tmax);
    if (h.hit) h.at.n = normalize(h.at.n);
    return h;
}

} // namespace

TEMPLATE_LIST_TEST_CASE("csg culling: leaf bounds and node bounds give identical hits",
                        "[geometry][csg]", PacketWidths) {
    constexpr int K = TestType::value;
    std::mt19937 rng(71 + K);
    std::uniform_real_distribution<float> u(-1.5f, 1.5f), n(-1.0f, 1.0f), far(-4.0f, 4.0f),
        len(0.1f, 3.0f);
    int hits = 0, rays_traced = 0;
    for (int trial = 0; trial < 400; ++trial) {
        Tree tl = random_tree(rng, 1 + trial % 12);
        Tree tn = tl;
        tl.set_culling(Culling::leaf_bounds);
        tn.set_culling(Culling::node_bounds);
        for (int k = 0; k < 6; ++k) {
            Ray rays[16];
            const Vec3 o{far(rng), far(rng), far(rng)};
            for (Ray& r : rays) {
                const Vec3 target{u(rng), u(rng), u(rng)};
                const Vec3 org = (k % 2) ? o : Vec3{u(rng), u(rng), u(rng)};
                Vec3 d = (k % 2) ? target - org : Vec3{n(rng), n(rng), n(rng)};
                if (length(d) < 1e-3f) d = {0, 0, 1};
                if (k == 4) d.y = 0.0f; // a zero component: the flat slab case
                r = {org, d, k % 3 == 1 ? 0.5f : 0.0f, k % 3 == 0 ? len(rng) : kInf};
            }
            for (const Ray& r : rays) {
                const CsgHit want = oracle(tn, r);
                REQUIRE(same_hit(intersect1(tl, r), want));
                REQUIRE(same_hit(intersect1(tn, r), want));
                REQUIRE(occluded1(tl, r) == want.hit);
                REQUIRE(occluded1(tn, r) == want.hit);
                hits += want.hit, ++rays_traced;
            }
            const std::uint32_t bits =
                k < 2 ? (1u << K) - 1 : std::uint32_t(rng()) & ((1u << K) - 1);
            check_packet<K, kSpanCapacity>(tl, rays, bits);
            check_packet<K, kSpanCapacity>(tn, rays, bits);
            check_packet<K, 2>(tl, rays, bits);
        }
    }
    CHECK(hits > rays_traced / 10);
}

TEMPLATE_LIST_TEST_CASE("csg packets on a die: any hit from outside, inside and the surface",
                        "[geometry][csg]", PacketWidths) {
    constexpr int K = TestType::value;
    std::mt19937 rng(5 + K);
    std::uniform_real_distribution<float> u(-0.85f, 0.85f), n(-1.0f, 1.0f), far(-3.0f, 3.0f),
        len(0.05f, 2.0f);
    int inside = 0, surface = 0, occluded_rays = 0, total = 0;
    for (bool chain : {false, true}) {
        TestDie shape;
        shape.chain = chain;
        Tree die = make_test_die(shape);
        REQUIRE(die.leaves().size() == 54);
        for (Culling c : {Culling::node_bounds, Culling::leaf_bounds}) {
            die.set_culling(c);
            for (int k = 0; k < 300; ++k) {
                Ray rays[16];
                for (Ray& r : rays) {
                    Vec3 d{n(rng), n(rng), n(rng)};
                    if (length(d) < 1e-3f) d = {1, 0, 0};
                    const int kind = k % 3;
                    Vec3 org{u(rng), u(rng), u(rng)};
                    if (kind == 0) {
                        org = {far(rng), far(rng), far(rng)};
                        d = Vec3{u(rng), u(rng), u(rng)} - org;
                    } else if (kind == 2) {
                        // A point on the surface: where a ray from outside first hits.
                        const Vec3 from{far(rng), far(rng), far(rng)};
                        const Ray probe{from, Vec3{u(rng), u(rng), u(rng)} - from, 0, kInf};
                        const CsgHit h = intersect1(die, probe);
                        if (h.hit) org = probe.org + probe.dir * h.at.t, ++surface;
                    }
                    if (kind == 1 && contains(die, die.root(), org)) ++inside;
                    r = {org, d, 0.0f, (k / 3) % 2 ? len(rng) : kInf};
                }
                const std::uint32_t bits =
                    k % 4 == 0 ? std::uint32_t(rng()) & ((1u << K) - 1) : (1u << K) - 1;
                for (const Ray& r : rays) REQUIRE(same_hit(intersect1(die, r), oracle(die, r)));
                check_packet<K, kSpanCapacity>(die, rays, bits);
                const vbool<K> occ = occluded<K>(die, pack<K>(rays), lane_mask<K>(bits));
                occluded_rays += count(occ);
                total += count(lane_mask<K>(bits));
            }
        }
    }
    CHECK(inside > 100);
    CHECK(surface > 100);
    CHECK(occluded_rays > total / 4);
    CHECK(occluded_rays < total);
}

namespace {

/// What transmit's fallback computes, from the scalar evaluator: the product of pass over the
/// boundaries in (tmin, tmax], spans in order, then surface hits.
template <class Pass>
Vec3 scalar_transmit(const Tree& tree, const Ray& ray, Pass& pass) {
    const Spans s = evaluate(tree, tree.root(), ray);
    Vec3 f{1, 1, 1};
    const auto cross = [&](const Boundary& b) {
        if (b.t > ray.tmin && b.t <= ray.tmax) f = f * pass(b.leaf, b.prim);
    };
    for (const Span& span : s.spans) cross(span.in), cross(span.out);
    for (const Boundary& b : s.points) cross(b);
    return f;
}

/// Unions of analytic leaves on a grid of quarter units: boxes that share faces or touch end to
/// end, spheres and cylinders repeated exactly (equal entries and exits), so that the grouped
/// unions meet every tie. Some unions sit under a difference or an intersection, some include
/// a mesh (which no group takes).
Tree coincident_tree(std::mt19937& rng, int leaves) {
    std::uniform_int_distribution<int> cell(-3, 3), half(1, 3), kind(0, 5), op(0, 5);
    Tree tree;
    std::vector<std::int32_t> pool;
    for (int i = 0; i < leaves; ++i) {
        const Vec3 c{0.25f * float(cell(rng)), 0.25f * float(cell(rng)), 0.25f * float(cell(rng))};
        const float s = 0.25f * float(half(rng));
        const int k = kind(rng);
        if (k <= 2) {
            pool.push_back(
                tree.box({Affine::translate(c), {2 * s, 0.5f * float(half(rng)), 2 * s}}));
        } else if (k == 3) {
            pool.push_back(tree.sphere({Affine::translate(c), s}));
        } else if (k == 4) {
            pool.push_back(tree.cylinder({Affine::translate(c), s, 2 * s}));
        } else if (!pool.empty()) {
            // A copy of an earlier leaf: the same span, leaf by leaf.
            const Leaf& l = tree.leaves()[std::size_t(tree.nodes()[std::size_t(pool.back())].a)];
            const Affine place = l.world_to_object.inverse();
            if (l.kind == LeafKind::sphere)
                pool.push_back(tree.sphere({place, l.radius}));
            else if (l.kind == LeafKind::cylinder)
                pool.push_back(tree.cylinder({place, l.radius, l.height}));
            else if (l.kind == LeafKind::box)
                pool.push_back(tree.box({place, l.half_size * 2.0f}));
            else
                pool.push_back(tree.mesh(box_mesh(c - Vec3{s, s, s}, c + Vec3{s, s, s})));
        } else {
            pool.push_back(tree.mesh(box_mesh(c - Vec3{s, s, s}, c + Vec3{s, s, s})));
        }
    }
    while (pool.size() > 1) {
        // Mostly unions of neighbours, so that groups form; now and then another operator.
        const std::size_t i = std::uniform_int_distribution<std::size_t>(0, pool.size() - 2)(rng);
        const std::int32_t a = pool[i], b = pool[i + 1];
        const int o = op(rng);
        pool[i] = o < 4 ? tree.unite(a, b) : o == 4 ? tree.subtract(a, b) : tree.intersect(a, b);
        pool.erase(pool.begin() + std::ptrdiff_t(i + 1));
    }
    return tree;
}

} // namespace

TEMPLATE_LIST_TEST_CASE("csg packets: grouped unions on coincident, touching and repeated leaves",
                        "[geometry][csg]", PacketWidths) {
    constexpr int K = TestType::value;
    std::mt19937 rng(23 + K);
    std::uniform_int_distribution<int> grid(-8, 8), axis(0, 5), pick(0, 3);
    const auto pass = [](std::int32_t leaf, std::int32_t prim) {
        // A different factor per leaf and end, so that a boundary credited to the wrong leaf
        // changes the product.
        const float f = 1.0f - 0.0078125f * float(leaf % 64) - 0.001953125f * float(prim % 4);
        return Vec3{f, f * f, leaf % 7 == 3 ? 0.0f : 1.0f - f};
    };
    int groups = 0, hits = 0;
    for (int trial = 0; trial < 400; ++trial) {
        Tree tree = coincident_tree(rng, 2 + trial % 12);
        for (std::size_t i = 0; i < tree.nodes().size(); ++i) {
            int size;
            groups += tree.union_group(std::int32_t(i), size) != nullptr;
        }
        for (int k = 0; k < 6; ++k) {
            Ray rays[16];
            for (Ray& r : rays) {
                // Origins on the grid (on faces, edges and centres), directions along the axes
                // (grazing faces) or diagonals; interval ends on the grid too.
                const Vec3 org{0.125f * float(grid(rng)), 0.125f * float(grid(rng)),
                               0.125f * float(grid(rng))};
                Vec3 d{0, 0, 0};
                const int a = axis(rng);
                if (pick(rng) == 0) {
                    d = {float(grid(rng)), float(grid(rng)), float(grid(rng))};
                    if (length(d) == 0.0f) d = {1, 1, 1};
                } else {
                    d[a % 3] = a < 3 ? 1.0f : -1.0f;
                }
                const float tmax = k % 2 ? 0.125f * float(8 + grid(rng)) : kInf;
                r = {org, d, k % 3 == 0 ? 0.0f : 0.125f * float(pick(rng)), tmax};
            }
            const std::uint32_t bits =
                k == 0 ? (1u << K) - 1 : std::uint32_t(rng()) & ((1u << K) - 1);
            for (Culling c : {Culling::leaf_bounds, Culling::node_bounds}) {
                tree.set_culling(c);
                check_packet<K, kSpanCapacity>(tree, rays, bits);
                const Vec3v<K> through = transmit<K>(tree, pack<K>(rays), lane_mask<K>(bits), pass);
                for (int l = 0; l < K; ++l) {
                    INFO("lane " << l);
                    const Vec3 got = lane(through, l);
                    const Vec3 want =
                        (bits >> l & 1) ? scalar_transmit(tree, rays[l], pass) : Vec3{1, 1, 1};
                    REQUIRE(got.x == want.x);
                    REQUIRE(got.y == want.y);
                    REQUIRE(got.z == want.z);
                }
            }
            for (int l = 0; l < K; ++l) hits += intersect1(tree, rays[l]).hit;
        }
    }
    CHECK(groups > 500);
    CHECK(hits > 1000);
}
