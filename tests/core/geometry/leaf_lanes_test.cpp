// Triangle leaves tested ray by ray (leaf_by_lanes, leaf_lanes in core/geometry/leaf_intersect.h):
// a packet of which only a few lanes reach a leaf of eight triangles tests those lanes one by one,
// and every result (closest hit, any hit, transmit's pass and redo) must be the single-ray
// kernel's, bit for bit, with the lanes that missed the leaf left untouched.

#include <vector>

#include "core/geometry/geometry.h"
#include "core/geometry/leaf_intersect.h"
#include "core/geometry/ray_stream.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;

namespace {

/// Eight triangles in a row at z = 0, triangle i over x in [i, i + 0.8], y in [0, 1]; built with
/// min_leaf_size 9 they are one leaf whose box is [0, 7.8] x [0, 1] x [0, 0].
GeometryInput row_of_eight() {
    GeometryInput in;
    for (int i = 0; i < 8; ++i) {
        const float x = float(i);
        in.triangles.push_back({{x, 0, 0}, {x + 0.8f, 0, 0}, {x, 1, 0}});
    }
    return in;
}

bvh::Config one_leaf() {
    bvh::Config c;
    c.min_leaf_size = 9;
    return c;
}

/// K rays of one octant from above the row: lane 0 at triangle 3, lane 1 at triangle 6, lane 2
/// between triangles 1 and 2 (inside the leaf's box, no triangle), the others past the row at
/// y = 3 (outside the leaf's box but inside the packet's frustum), so that three lanes reach the
/// leaf. With shared_origin false the origins differ slightly per lane.
template <int K>
std::vector<Ray> packet_rays(bool shared_origin) {
    std::vector<Ray> rays;
    for (int l = 0; l < K; ++l) {
        const Vec3 org{-1.0f + (shared_origin ? 0.0f : 0.01f * float(l)), -1.0f, 5.0f};
        Vec3 target{0.5f + 0.37f * float(l), 3.0f, 0};
        if (l == 0) target = {3.2f, 0.3f, 0};
        if (l == 1) target = {6.1f, 0.6f, 0};
        if (l == 2) target = {1.9f, 0.5f, 0};
        rays.push_back({org, target - org, 0.0f, kInf});
    }
    return rays;
}

} // namespace

TEST_CASE("a leaf of eight triangles that two or three lanes reach goes ray by ray",
          "[geometry][traversal]") {
    // The rule: lanes times blocks of kLeafLanes triangles, at kLaneCost packet tests each,
    // against one packet test per triangle.
    CHECK(leaf_by_lanes(8, 1));
    CHECK(leaf_by_lanes(8, 3));
    CHECK_FALSE(leaf_by_lanes(8, 4));
    CHECK(leaf_by_lanes(4, 1));
    CHECK_FALSE(leaf_by_lanes(4, 2));
    CHECK_FALSE(leaf_by_lanes(2, 1));
    CHECK_FALSE(leaf_by_lanes(1, 1));
    CHECK(leaf_by_lanes(16, 3)); // two blocks
    CHECK_FALSE(leaf_by_lanes(16, 4));
}

TEMPLATE_LIST_TEST_CASE("leaves tested ray by ray give the single-ray kernel's hits",
                        "[geometry][traversal]", PacketWidths) {
    constexpr int K = TestType::value;
    Geometry g = Geometry::build(row_of_eight(), one_leaf());
    for (const bool shared : {true, false}) {
        const std::vector<Ray> rays = packet_rays<K>(shared);
        RayStream stream;
        for (const Ray& r : rays) stream.push(r);
        const vbool<K> active = stream.active<K>(0);
        const HitK<K> h = g.intersect<K>(stream.packet<K>(0), active);
        const vbool<K> occ = g.occluded<K>(stream.packet<K>(0), active);
        for (int l = 0; l < K; ++l) {
            const Hit one = g.intersect1(rays[std::size_t(l)]);
            INFO("shared origin " << shared << ", lane " << l);
            CHECK(lane(h.prim, l) == one.prim);
            CHECK(lane(occ, l) == (one.prim >= 0));
            if (one.prim < 0) continue;
            CHECK(lane(h.t, l) == one.t);
            CHECK(lane(h.u, l) == one.u);
            CHECK(lane(h.v, l) == one.v);
            CHECK(lane(h.ng.z, l) == one.ng.z);
        }
        // The known answers: triangle 3 for lane 0, 6 for lane 1, no hit elsewhere; t = 1 (the
        // directions end on the plane).
        CHECK(lane(h.prim, 0) == 3);
        CHECK(lane(h.prim, 1) == 6);
        CHECK(lane(h.t, 0) == Approx(1.0f));
        for (int l = 2; l < K; ++l) CHECK(lane(h.prim, l) == -1);
    }
}

TEMPLATE_LIST_TEST_CASE("transmit through a leaf tested ray by ray: opaque and transparent",
                        "[geometry][transmit]", PacketWidths) {
    constexpr int K = TestType::value;
    Geometry g = Geometry::build(row_of_eight(), one_leaf());
    // Triangle 3 opaque, triangle 6 transparent: lane 0 is dark, lane 1 is the caller's (a
    // transparent surface outside a CSG tree), the others pass in full.
    Transmission pass;
    pass.triangle.assign(8, Vec3{0, 0, 0});
    pass.triangle[6] = {0.5f, 0.5f, 0.5f};
    g.set_transmission(pass);
    const std::vector<Ray> rays = packet_rays<K>(true);
    RayStream stream;
    for (Ray r : rays) {
        r.tmax = 2.0f; // past the plane
        stream.push(r);
    }
    std::vector<Vec3> through;
    std::vector<std::uint8_t> redo;
    g.transmit(stream, through, redo);
    CHECK(redo[0] == 0);
    CHECK(through[0].x == 0.0f);
    CHECK(redo[1] == 1);
    for (int l = 2; l < K; ++l) {
        INFO("lane " << l);
        CHECK(redo[std::size_t(l)] == 0);
        CHECK(through[std::size_t(l)].x == 1.0f);
    }
}
