// core/geometry/triangle.h: the watertight test on shared edges and vertices, packets vs scalar.

#include <cmath>
#include <random>

#include "core/geometry/triangle.h"
#include "tests/support/packet_rays.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;

TEST_CASE("a ray through the middle of a triangle reports t and barycentrics",
          "[geometry][triangle]") {
    const Vec3 v0{0, 0, 0}, v1{1, 0, 0}, v2{0, 1, 0};
    const Ray ray{{0.25f, 0.25f, 2.0f}, {0, 0, -1}, 0.0f, kInf};
    const auto h = intersect_triangle<1>(TriangleRay<1>(ray), true, v0, v1, v2);
    REQUIRE(h.hit);
    CHECK(h.t == Approx(2.0f));
    CHECK(h.u == Approx(0.25f));
    CHECK(h.v == Approx(0.25f));
    // Back face: hit too (no culling), same distance.
    const Ray up{{0.25f, 0.25f, -2.0f}, {0, 0, 1}, 0.0f, kInf};
    CHECK(intersect_triangle<1>(TriangleRay<1>(up), true, v0, v1, v2).hit);
    // Outside, behind the origin, beyond tmax, inactive.
    const Ray outside{{1.25f, 0.25f, 2.0f}, {0, 0, -1}, 0.0f, kInf};
    CHECK_FALSE(intersect_triangle<1>(TriangleRay<1>(outside), true, v0, v1, v2).hit);
    const Ray away{{0.25f, 0.25f, 2.0f}, {0, 0, 1}, 0.0f, kInf};
    CHECK_FALSE(intersect_triangle<1>(TriangleRay<1>(away), true, v0, v1, v2).hit);
    const Ray short_ray{{0.25f, 0.25f, 2.0f}, {0, 0, -1}, 0.0f, 1.5f};
    CHECK_FALSE(intersect_triangle<1>(TriangleRay<1>(short_ray), true, v0, v1, v2).hit);
    CHECK_FALSE(intersect_triangle<1>(TriangleRay<1>(ray), false, v0, v1, v2).hit);
}

TEST_CASE("rays through a shared edge or vertex never slip between triangles",
          "[geometry][triangle]") {
    // A fan of triangles around a vertex at magnitudes up to 1e5; rays aimed exactly at the shared
    // edges (and the shared vertex) must hit at least one triangle of the fan.
    std::mt19937 rng(81);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (float scale : {1e-3f, 1.0f, 1e3f, 1e5f}) {
        const Vec3 c{u(rng) * scale, u(rng) * scale, u(rng) * scale};
        constexpr int kFan = 7;
        Vec3 rim[kFan];
        for (int i = 0; i < kFan; ++i) {
            const float a = 6.2831853f * float(i) / kFan;
            rim[i] = c + Vec3{std::cos(a), std::sin(a), 0.3f * u(rng)} * scale;
        }
        int misses = 0;
        for (int k = 0; k < 2000; ++k) {
            const int i = k % kFan;
            // A point on edge (c, rim[i]), or c itself.
            const float s = (k % 13 == 0) ? 0.0f : (u(rng) + 1.0f) * 0.5f;
            const Vec3 target = c + (rim[i] - c) * s;
            const Vec3 org = target + Vec3{u(rng) * 0.3f, u(rng) * 0.3f, 1.0f} * (3.0f * scale);
            const Ray ray{org, target - org, 0.0f, kInf};
            const TriangleRay<1> tr(ray);
            bool hit = false;
            for (int j = 0; j < kFan; ++j)
                hit |= intersect_triangle<1>(tr, true, c, rim[j], rim[(j + 1) % kFan]).hit;
            misses += hit ? 0 : 1;
        }
        INFO("scale " << scale);
        CHECK(misses == 0);
    }
}

TEMPLATE_LIST_TEST_CASE("packet triangle hits equal scalar hits lane by lane",
                        "[geometry][triangle]", PacketWidths) {
    constexpr int K = TestType::value;
    std::mt19937 rng(82);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    alignas(64) float o[3][16], d[3][16];
    for (int round = 0; round < 300; ++round) {
        const Vec3 v0{u(rng), u(rng), u(rng)}, v1{u(rng), u(rng), u(rng)},
            v2{u(rng), u(rng), u(rng)};
        for (int l = 0; l < K; ++l) {
            for (int k = 0; k < 3; ++k) {
                o[k][l] = u(rng) * 3.0f;
                // Every dominant axis and sign, and exact zeros in some components.
                d[k][l] = (l + k + round) % 5 == 0 ? 0.0f : u(rng);
            }
            if (d[0][l] == 0 && d[1][l] == 0 && d[2][l] == 0) d[2][l] = -1.0f;
        }
        RayK<K> rays = pips::test::packet_rays<K>(o, d);
        const vbool<K> active = first_lanes<K>(K - round % 3);
        const auto h = intersect_triangle<K>(TriangleRay<K>(rays), active, v0, v1, v2);
        for (int l = 0; l < K; ++l) {
            const Ray r = pips::test::lane_ray(o, d, l);
            const auto s = intersect_triangle<1>(TriangleRay<1>(r), lane(active, l), v0, v1, v2);
            REQUIRE(lane(h.hit, l) == s.hit);
            if (s.hit) {
                CHECK(lane(h.t, l) == s.t);
                CHECK(lane(h.u, l) == s.u);
                CHECK(lane(h.v, l) == s.v);
            }
        }
    }
}

TEMPLATE_LIST_TEST_CASE("the shared-permutation fast path of coherent packets equals scalar hits",
                        "[geometry][triangle]", PacketWidths) {
    constexpr int K = TestType::value;
    std::mt19937 rng(85);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    alignas(64) float o[3][16], d[3][16];
    int uniform_packets = 0;
    for (int round = 0; round < 300; ++round) {
        const Vec3 v0{u(rng), u(rng), 0.1f * u(rng)}, v1{u(rng), u(rng), 0.1f * u(rng)},
            v2{u(rng), u(rng), 0.1f * u(rng)};
        for (int l = 0; l < K; ++l) {
            // A pinhole's rays down -z; in some rounds one lane runs along x instead.
            o[0][l] = 0.1f * u(rng), o[1][l] = 0.1f * u(rng), o[2][l] = 3.0f;
            d[0][l] = 0.3f * u(rng), d[1][l] = 0.3f * u(rng), d[2][l] = -1.0f;
            if (round % 4 == 0 && l == K / 2) d[0][l] = 5.0f;
        }
        const RayK<K> rays = pips::test::packet_rays<K>(o, d);
        const vbool<K> active = first_lanes<K>(K);
        TriangleRay<K> tr(rays);
        tr.use_uniform_permutation(active);
        uniform_packets += tr.uniform_kz >= 0;
        CHECK((tr.uniform_kz >= 0) == (round % 4 != 0));
        const auto h = intersect_triangle<K>(tr, active, v0, v1, v2);
        for (int l = 0; l < K; ++l) {
            const Ray r = pips::test::lane_ray(o, d, l);
            const auto s = intersect_triangle<1>(TriangleRay<1>(r), true, v0, v1, v2);
            REQUIRE(lane(h.hit, l) == s.hit);
            if (s.hit) {
                CHECK(lane(h.t, l) == s.t);
                CHECK(lane(h.u, l) == s.u);
            }
        }
    }
    CHECK(uniform_packets == 225);
}

TEMPLATE_LIST_TEST_CASE(
    "a hit lies strictly past tmin and not past tmax: a restarted ray does not find it again",
    "[geometry][triangle]", PacketWidths) {
    // Long thin slivers at random, rays at random: the scaled comparison and the division round
    // differently, so without the check on the divided t some restarts find the same hit again.
    constexpr int K = TestType::value;
    std::mt19937 rng(21);
    std::uniform_real_distribution<float> u(-6.0f, 6.0f), w(0.02f, 0.1f), z(0.2f, 4.0f);
    int hits = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const Vec3 a{u(rng), u(rng), z(rng)}, b{u(rng), u(rng), z(rng)};
        const Vec3 c = b + Vec3{w(rng), w(rng), w(rng)};
        // Aimed at a random point of the triangle, reached at a random t in (0, 1).
        float s = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
        float r = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
        if (s + r > 1.0f) s = 1.0f - s, r = 1.0f - r;
        const Vec3 on = a + (b - a) * s + (c - a) * r;
        const Vec3 from{u(rng), u(rng), 0.001f};
        const float reach = std::uniform_real_distribution<float>(0.05f, 0.95f)(rng);
        const Ray ray{from, (on - from) * (1.0f / reach), 0.0f, 1.0f};
        const auto h = intersect_triangle<1>(TriangleRay<1>(ray), true, a, b, c);
        if (!h.hit) continue;
        ++hits;
        CHECK(h.t > ray.tmin);
        CHECK(h.t <= ray.tmax);
        Ray again = ray;
        again.tmin = h.t;
        CHECK_FALSE(intersect_triangle<1>(TriangleRay<1>(again), true, a, b, c).hit);
        Ray shorter = ray;
        shorter.tmax = std::nextafter(h.t, 0.0f);
        CHECK_FALSE(intersect_triangle<1>(TriangleRay<1>(shorter), true, a, b, c).hit);
        // The same restarted ray in every lane of a packet.
        const RayK<K> packet{Vec3v<K>(again.org), Vec3v<K>(again.dir), vfloat<K>(again.tmin),
                             vfloat<K>(again.tmax)};
        const vbool<K> all = vfloat<K>(0.0f) == vfloat<K>(0.0f);
        CHECK(none(intersect_triangle<K>(TriangleRay<K>(packet), all, a, b, c).hit));
    }
    CHECK(hits > 15000);
}
