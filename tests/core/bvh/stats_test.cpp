// core/bvh/stats.h: the kernels count their work when given a TraversalStats, in any build, and
// give the same hits with and without one.

#include <limits>

#include "core/geometry/geometry.h"

#include "catch2/catch.hpp"

using namespace pips;

TEST_CASE("traversal statistics are counted when asked, with the same hits", "[bvh][stats]") {
    GeometryInput in;
    for (int i = 0; i < 64; ++i) {
        const float x = float(i);
        in.triangles.push_back({{x, 0, 0}, {x + 1, 0, 0}, {x, 1, 0}});
    }
    const Geometry g = Geometry::build(in);
    bvh::TraversalStats single, packet, shadow;
    const Ray ray{{10.2f, 0.2f, 5}, {0, 0, -1}, 0, kInf};
    const Hit h = g.intersect1(ray, &single);
    REQUIRE(h.prim == 10);
    CHECK(g.intersect1(ray).t == h.t);
    CHECK(single.rays == 1);
    CHECK(single.node_visits > 0);
    CHECK(single.prim_tests > 0);
    // count1 is the same count.
    const bvh::TraversalStats c = g.count1(ray);
    CHECK(c.node_visits == single.node_visits);
    CHECK(c.prim_tests == single.prim_tests);

    RayK<W> rays{Vec3v<W>(Vec3{10.2f, 0.2f, 5}), Vec3v<W>(Vec3{0, 0, -1}), vfloat<W>(0.0f),
                 vfloat<W>(kInf)};
    const HitK<W> hk = g.intersect<W>(rays, first_lanes<W>(W), &packet);
    REQUIRE(lane(hk.prim, W - 1) == 10);
    CHECK(lane(g.intersect<W>(rays, first_lanes<W>(W)).t, 0) == lane(hk.t, 0));
    CHECK(packet.rays == std::uint64_t(W));
    CHECK(packet.packet_steps > 0);
    CHECK(packet.active_lanes > 0);
    CHECK(packet.active_lanes <= packet.packet_steps * std::uint64_t(W));
    // All lanes take the same path: every step has every lane active, and each lane counts the
    // single ray's primitive tests.
    CHECK(packet.active_lanes == packet.packet_steps * std::uint64_t(W));
    CHECK(packet.prim_tests == single.prim_tests * std::uint64_t(W));

    const vbool<W> blocked = g.occluded<W>(rays, first_lanes<W>(3), &shadow);
    CHECK(movemask(blocked) == 0b111u);
    CHECK(shadow.rays == 3);
    CHECK(shadow.prim_tests > 0);

    // Only the lanes traced are counted: a struct handed to calls with no active lane, or whose
    // only active lanes hold rays that trace nothing (NaN origin), stays zero.
    bvh::TraversalStats untouched;
    (void)g.intersect<W>(rays, first_lanes<W>(0), &untouched);
    (void)g.occluded<W>(rays, first_lanes<W>(0), &untouched);
    const RayK<W> nan_rays{Vec3v<W>(Vec3{std::numeric_limits<float>::quiet_NaN(), 0.2f, 5}),
                           Vec3v<W>(Vec3{0, 0, -1}), vfloat<W>(0.0f), vfloat<W>(kInf)};
    CHECK(lane(g.intersect<W>(nan_rays, first_lanes<W>(W), &untouched).prim, 0) < 0);
    CHECK(movemask(g.occluded<W>(nan_rays, first_lanes<W>(W), &untouched)) == 0u);
    CHECK(untouched.rays == 0);
    CHECK(untouched.node_visits == 0);
    CHECK(untouched.prim_tests == 0);
    CHECK(untouched.packet_steps == 0);
    CHECK(untouched.active_lanes == 0);
}
