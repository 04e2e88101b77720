// core/geometry/sphere.h: spans through spheres near and far, grazing, packets vs scalar.

#include <cmath>
#include <random>

#include "core/geometry/sphere.h"
#include "tests/support/packet_rays.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;

TEST_CASE("the span through a unit sphere", "[geometry][sphere]") {
    const Ray ray{{0, 0, 5}, {0, 0, -2}, 0.0f, kInf};
    const auto s = intersect_sphere<1>(ray, {0, 0, 0}, 1.0f);
    REQUIRE(s.hit);
    CHECK(s.t0 == Approx(2.0f));
    CHECK(s.t1 == Approx(3.0f));
    const Ray inside{{0, 0, 0}, {1, 0, 0}, 0.0f, kInf};
    const auto si = intersect_sphere<1>(inside, {0, 0, 0}, 2.0f);
    REQUIRE(si.hit);
    CHECK(si.t0 == Approx(-2.0f));
    CHECK(si.t1 == Approx(2.0f));
    const Ray miss{{0, 1.01f, 5}, {0, 0, -1}, 0.0f, kInf};
    CHECK_FALSE(intersect_sphere<1>(miss, {0, 0, 0}, 1.0f).hit);
}

TEST_CASE("a small sphere 1e5 away is hit where it is, grazing rays included",
          "[geometry][sphere]") {
    const Vec3 centre{3e4f, -2e4f, 1e5f};
    // Offsets perpendicular to the line of sight, so `impact` is the ray's distance from centre.
    const Vec3 side = normalize(cross(centre, Vec3{0, 1, 0}));
    for (float impact : {0.0f, 0.7f, 0.99f, 0.999f}) {
        const Vec3 target = centre + side * impact;
        const Ray ray{{0, 0, 0}, target, 0.0f, kInf};
        const auto s = intersect_sphere<1>(ray, centre, 1.0f);
        INFO("impact " << impact);
        REQUIRE(s.hit);
        for (float t : {s.t0, s.t1})
            CHECK(std::fabs(double(length(ray.at(t) - centre)) - 1.0) < 0.03);
    }
    const Ray past{{0, 0, 0}, centre + side * 1.001f, 0.0f, kInf};
    CHECK_FALSE(intersect_sphere<1>(past, centre, 1.0f).hit);
}

TEMPLATE_LIST_TEST_CASE("packet sphere spans equal scalar spans", "[geometry][sphere]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    std::mt19937 rng(83);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    alignas(64) float o[3][16], d[3][16];
    for (int round = 0; round < 200; ++round) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const float r = 0.1f + std::fabs(u(rng));
        for (int l = 0; l < K; ++l)
            for (int k = 0; k < 3; ++k) o[k][l] = u(rng) * 4.0f, d[k][l] = u(rng);
        const RayK<K> rays = pips::test::packet_rays<K>(o, d);
        const auto s = intersect_sphere<K>(rays, c, r);
        for (int l = 0; l < K; ++l) {
            const Ray one = pips::test::lane_ray(o, d, l);
            const auto e = intersect_sphere<1>(one, c, r);
            REQUIRE(lane(s.hit, l) == e.hit);
            if (e.hit) {
                CHECK(lane(s.t0, l) == e.t0);
                CHECK(lane(s.t1, l) == e.t1);
            }
        }
    }
}
