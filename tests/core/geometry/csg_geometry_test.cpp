// CSG trees as primitives of Geometry's BVH: hits report the leaf's source (kind, prim), any hit
// ignores interior boundaries, packets equal single rays.

#include <cmath>
#include <random>
#include <vector>

#include "core/geometry/geometry.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;

namespace {

/// A floor of two triangles at z = -2, a plain sphere, and two CSG trees: a cube with a hole
/// along z (box source 7, cylinder source 3) and a card corner (quad & sphere, the quad's
/// triangles sourced from triangle 10).
GeometryInput scene() {
    GeometryInput in;
    in.triangles = {{{-10, -10, -2}, {10, -10, -2}, {10, 10, -2}},
                    {{-10, -10, -2}, {10, 10, -2}, {-10, 10, -2}}};
    in.spheres = {{Affine::translate({5, 0, 0}), 1.0f}};
    csg::Tree holed;
    const std::int32_t cube = holed.box({Affine::identity(), {2, 2, 2}});
    const std::int32_t hole = holed.cylinder({Affine::rotate({1, 0, 0}, 1.5707964f), 0.5f, 4.0f});
    holed.subtract(cube, hole);
    holed.set_source(cube, PrimKind::box, 7);
    holed.set_source(hole, PrimKind::cylinder, 3);
    in.csg.push_back(holed);
    csg::Tree card;
    const std::int32_t quad = card.surface(
        {{{-6, -1, 0}, {-4, -1, 0}, {-4, 1, 0}}, {{-6, -1, 0}, {-4, 1, 0}, {-6, 1, 0}}});
    const std::int32_t round = card.sphere({Affine::translate({-5, 0, 0}), 0.8f});
    card.intersect(quad, round);
    card.set_source(quad, PrimKind::triangle, 10);
    in.csg.push_back(card);
    return in;
}

} // namespace

TEST_CASE("geometry: csg trees are BVH primitives reporting their leaves", "[geometry][csg]") {
    const Geometry g = Geometry::build(scene());
    // Onto the cube's top face: the box leaf.
    Hit h = g.intersect1(Ray{{0.75f, 0, 5}, {0, 0, -1}, 0, kInf});
    CHECK(h.t == 4.0f);
    CHECK(PrimKind(h.kind) == PrimKind::box);
    CHECK(h.prim == 7);
    CHECK(h.ng.z == 1.0f);
    // Down the hole: through to the floor.
    h = g.intersect1(Ray{{0, 0, 5}, {0, 0, -1}, 0, kInf});
    CHECK(h.t == Approx(7.0f));
    CHECK(PrimKind(h.kind) == PrimKind::triangle);
    CHECK(h.prim <= 1);
    CHECK_FALSE(g.occluded1(Ray{{0.1f, 0.1f, 5}, {0, 0, -1}, 0, 6.5f}));
    CHECK(g.occluded1(Ray{{0.1f, 0.1f, 5}, {0, 0, -1}, 0, 7.5f}));
    // Sideways into the hole's wall: the cylinder leaf, normal out of the solid.
    h = g.intersect1(Ray{{0, 0, 0}, {1, 0, 0}, 0, kInf});
    CHECK(h.t == Approx(0.5f));
    CHECK(PrimKind(h.kind) == PrimKind::cylinder);
    CHECK(h.prim == 3);
    CHECK(h.ng.x == Approx(-1.0f));
    // The card: inside the disc its triangles, outside it the floor.
    h = g.intersect1(Ray{{-5.2f, 0.3f, 5}, {0, 0, -1}, 0, kInf});
    CHECK(h.t == Approx(5.0f));
    CHECK(PrimKind(h.kind) == PrimKind::triangle);
    CHECK((h.prim == 10 || h.prim == 11));
    CHECK(h.u == 0.0f);
    h = g.intersect1(Ray{{-5.9f, 0.9f, 5}, {0, 0, -1}, 0, kInf});
    CHECK(h.t == Approx(7.0f));
    CHECK(h.prim <= 1);
    // The plain sphere still works next to them.
    h = g.intersect1(Ray{{5, 0, 5}, {0, 0, -1}, 0, kInf});
    CHECK(PrimKind(h.kind) == PrimKind::sphere);
    CHECK(h.prim == 0);
    CHECK(h.t == Approx(4.0f));
    CHECK(g.bounds().contains({-6, 1, 0}));
}

TEMPLATE_LIST_TEST_CASE("geometry: csg packets equal single rays", "[geometry][csg]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    const Geometry g = Geometry::build(scene());
    std::mt19937 rng(21 + K);
    std::uniform_real_distribution<float> u(-7.0f, 7.0f), w(-1.5f, 1.5f);
    int csg_hits = 0;
    for (int trial = 0; trial < 300; ++trial) {
        alignas(64) float o[3][16], d[3][16];
        // Coherent: one origin above the scene, aimed at points near the trees.
        const Vec3 org{u(rng) * 0.2f, u(rng) * 0.2f, 6.0f};
        for (int l = 0; l < 16; ++l) {
            const Vec3 target{(trial % 2 ? -5.0f : 0.0f) + w(rng), w(rng), w(rng) - 1.0f};
            const Vec3 dir = target - org;
            o[0][l] = org.x, o[1][l] = org.y, o[2][l] = org.z;
            d[0][l] = dir.x, d[1][l] = dir.y, d[2][l] = dir.z;
        }
        const RayK<K> rays{{load<K>(o[0]), load<K>(o[1]), load<K>(o[2])},
                           {load<K>(d[0]), load<K>(d[1]), load<K>(d[2])},
                           vfloat<K>(0.0f),
                           vfloat<K>(trial % 3 == 0 ? 6.0f : kInf)};
        const std::uint32_t bits =
            trial % 4 ? (1u << K) - 1 : std::uint32_t(rng()) & ((1u << K) - 1);
        const vbool<K> active = lane_mask<K>(bits);
        const HitK<K> h = g.intersect<K>(rays, active);
        const vbool<K> occ = g.occluded<K>(rays, active);
        for (int l = 0; l < K; ++l) {
            if (!((bits >> l) & 1)) continue;
            const Ray r{{o[0][l], o[1][l], o[2][l]},
                        {d[0][l], d[1][l], d[2][l]},
                        0.0f,
                        trial % 3 == 0 ? 6.0f : kInf};
            const Hit s = g.intersect1(r);
            INFO("lane " << l);
            REQUIRE(lane(h.prim, l) == s.prim);
            REQUIRE(lane(occ, l) == g.occluded1(r));
            if (s.prim < 0) continue;
            REQUIRE(lane(h.kind, l) == s.kind);
            REQUIRE(lane(h.t, l) == s.t);
            const Vec3 n = lane(h.ng, l);
            REQUIRE(n.x == Approx(s.ng.x).margin(1e-6));
            REQUIRE(n.y == Approx(s.ng.y).margin(1e-6));
            REQUIRE(n.z == Approx(s.ng.z).margin(1e-6));
            csg_hits += PrimKind(s.kind) == PrimKind::box ||
                        PrimKind(s.kind) == PrimKind::cylinder || s.prim >= 10;
        }
    }
    CHECK(csg_hits > 500);
}
