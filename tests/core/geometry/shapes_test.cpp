// core/geometry/{sphere,cylinder,box}.h: spans and normals on the hard cases, packets vs scalar.

#include <cmath>
#include <random>

#include "core/geometry/box.h"
#include "core/geometry/cylinder.h"
#include "core/geometry/sphere.h"
#include "tests/support/float_cases.h"
#include "tests/support/packet_rays.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;

TEST_CASE("cylinder: side, caps, axis-parallel and grazing rays", "[geometry][cylinder]") {
    // Radius 1, height 2: |y| <= 1, x^2 + z^2 <= 1.
    const auto side = intersect_cylinder<1>(Ray{{-5, 0, 0}, {1, 0, 0}, 0, kInf}, 1.0f, 2.0f);
    REQUIRE(side.hit);
    CHECK(side.t0 == Approx(4.0f));
    CHECK(side.t1 == Approx(6.0f));
    CHECK(side.n0.x == Approx(-1.0f));
    CHECK(side.n1.x == Approx(1.0f));
    // Down the axis: through both caps.
    const auto axis = intersect_cylinder<1>(Ray{{0.5f, 5, 0}, {0, -1, 0}, 0, kInf}, 1.0f, 2.0f);
    REQUIRE(axis.hit);
    CHECK(axis.t0 == Approx(4.0f));
    CHECK(axis.t1 == Approx(6.0f));
    CHECK(axis.n0.y == 1.0f);
    CHECK(axis.n1.y == -1.0f);
    // Parallel to the axis outside the radius: miss.
    CHECK_FALSE(intersect_cylinder<1>(Ray{{1.5f, 5, 0}, {0, -1, 0}, 0, kInf}, 1.0f, 2.0f).hit);
    // Parallel to the caps above the top: miss; exactly in the top plane: inside (boundary).
    CHECK_FALSE(intersect_cylinder<1>(Ray{{-5, 1.5f, 0}, {1, 0, 0}, 0, kInf}, 1.0f, 2.0f).hit);
    CHECK(intersect_cylinder<1>(Ray{{-5, 1.0f, 0}, {1, 0, 0}, 0, kInf}, 1.0f, 2.0f).hit);
    // Through a cap and out of the side.
    const auto slant = intersect_cylinder<1>(Ray{{0, 1.5f, 0}, {1, -1, 0}, 0, kInf}, 1.0f, 2.0f);
    REQUIRE(slant.hit);
    CHECK(slant.t0 == Approx(0.5f));
    CHECK(slant.n0.y == 1.0f);
    CHECK(slant.t1 == Approx(1.0f));
    CHECK(slant.n1.x == Approx(1.0f));
    // Tangent to the side: touches (t0 == t1) or misses by rounding, never NaN.
    const auto tangent = intersect_cylinder<1>(Ray{{-5, 0, 1}, {1, 0, 0}, 0, kInf}, 1.0f, 2.0f);
    if (tangent.hit) CHECK(tangent.t0 == Approx(tangent.t1).margin(1e-3));
    CHECK_FALSE(intersect_cylinder<1>(Ray{{-5, 0, 1.0001f}, {1, 0, 0}, 0, kInf}, 1.0f, 2.0f).hit);
    // A zero direction: no span.
    CHECK_FALSE(intersect_cylinder<1>(Ray{{0, 0, 0}, {0, 0, 0}, 0, kInf}, 1.0f, 2.0f).hit);
}

TEST_CASE("box: faces, parallel rays, rays in a face plane, from inside", "[geometry][box]") {
    const Vec3 half{1, 2, 3};
    const auto x = intersect_box<1>(Ray{{-5, 0, 0}, {1, 0, 0}, 0, kInf}, half);
    REQUIRE(x.hit);
    CHECK(x.t0 == 4.0f);
    CHECK(x.t1 == 6.0f);
    CHECK(x.n0.x == -1.0f);
    CHECK(x.n1.x == 1.0f);
    CHECK(x.n0.y == 0.0f);
    // Parallel to the y faces, outside them: miss.
    CHECK_FALSE(intersect_box<1>(Ray{{-5, 2.5f, 0}, {1, 0, 0}, 0, kInf}, half).hit);
    // Exactly in the y = 2 face plane: the boundary counts as inside, no NaN.
    const auto face = intersect_box<1>(Ray{{-5, 2.0f, 0}, {1, 0, 0}, 0, kInf}, half);
    REQUIRE(face.hit);
    CHECK(face.t0 == 4.0f);
    // From inside: entry behind the origin.
    const auto inside = intersect_box<1>(Ray{{0, 0, 0}, {0, 0, 1}, 0, kInf}, half);
    REQUIRE(inside.hit);
    CHECK(inside.t0 == -3.0f);
    CHECK(inside.t1 == 3.0f);
    CHECK(inside.n1.z == 1.0f);
    CHECK_FALSE(intersect_box<1>(Ray{{0, 0, 0}, {0, 0, 0}, 0, kInf}, half).hit);
}

TEMPLATE_LIST_TEST_CASE("packet cylinder and box spans equal the scalar ones",
                        "[geometry][cylinder][box]", PacketWidths) {
    constexpr int K = TestType::value;
    std::mt19937 rng(84);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    alignas(64) float o[3][16], d[3][16];
    for (int round = 0; round < 300; ++round) {
        for (int l = 0; l < K; ++l) {
            for (int k = 0; k < 3; ++k) {
                o[k][l] = u(rng) * 3.0f;
                d[k][l] = (l + k + round) % 4 == 0 ? 0.0f : u(rng); // axis-parallel lanes
            }
        }
        const RayK<K> rays = pips::test::packet_rays<K>(o, d);
        const auto cyl = intersect_cylinder<K>(rays, 0.8f, 1.5f);
        const auto box = intersect_box<K>(rays, {0.5f, 1.0f, 1.5f});
        for (int l = 0; l < K; ++l) {
            const Ray r = pips::test::lane_ray(o, d, l);
            const auto c1 = intersect_cylinder<1>(r, 0.8f, 1.5f);
            const auto b1 = intersect_box<1>(r, {0.5f, 1.0f, 1.5f});
            REQUIRE(lane(cyl.hit, l) == c1.hit);
            REQUIRE(lane(box.hit, l) == b1.hit);
            if (c1.hit) {
                CHECK(pips::test::same_float(lane(cyl.t0, l), c1.t0));
                CHECK(pips::test::same_float(lane(cyl.t1, l), c1.t1));
                CHECK(pips::test::same_float(lane(cyl.n0.y, l), c1.n0.y));
            }
            if (b1.hit) {
                CHECK(pips::test::same_float(lane(box.t0, l), b1.t0));
                CHECK(pips::test::same_float(lane(box.t1, l), b1.t1));
                CHECK(pips::test::same_float(lane(box.n1.x, l), b1.n1.x));
            }
        }
    }
}
