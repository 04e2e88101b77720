// core/bvh/stats.h: traversal statistics count in PIPS_STATS builds and cost nothing otherwise.

#include "core/geometry/geometry.h"

#include "catch2/catch.hpp"

using namespace pips;

TEST_CASE("traversal statistics are counted only in PIPS_STATS builds", "[bvh][stats]") {
    GeometryInput in;
    for (int i = 0; i < 64; ++i) {
        const float x = float(i);
        in.triangles.push_back({{x, 0, 0}, {x + 1, 0, 0}, {x, 1, 0}});
    }
    const Geometry g = Geometry::build(in);
    bvh::TraversalStats single, packet;
    const Hit h = g.intersect1(Ray{{10.2f, 0.2f, 5}, {0, 0, -1}, 0, kInf}, &single);
    REQUIRE(h.prim == 10);
    RayK<W> rays{Vec3v<W>(Vec3{10.2f, 0.2f, 5}), Vec3v<W>(Vec3{0, 0, -1}), vfloat<W>(0.0f),
                 vfloat<W>(kInf)};
    const HitK<W> hk = g.intersect<W>(rays, first_lanes<W>(W), &packet);
    REQUIRE(lane(hk.prim, W - 1) == 10);
#if defined(PIPS_STATS)
    CHECK(single.rays == 1);
    CHECK(single.node_visits > 0);
    CHECK(single.prim_tests > 0);
    CHECK(packet.rays == std::uint64_t(W));
    CHECK(packet.packet_steps > 0);
    CHECK(packet.active_lanes > 0);
    CHECK(packet.active_lanes <= packet.packet_steps * std::uint64_t(W));
#else
    // Compiled out: the kernels never touch the counters.
    CHECK(single.rays == 0);
    CHECK(single.node_visits == 0);
    CHECK(packet.packet_steps == 0);
#endif
}
