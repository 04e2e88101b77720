// core/math/offset.h: spawned origins land on the right side of the surface at every scale.

#include <cmath>
#include <random>

#include "core/geometry/geometry.h"
#include "core/math/offset.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;

TEST_CASE("offset origins leave the triangle they were computed on, from 1e-6 to 1e7",
          "[math][offset]") {
    // Hit points are interpolated from the triangle's vertices, as intersectors report them at
    // shading time (Wächter and Binder's premise: the error of each coordinate is relative to
    // that coordinate's magnitude). The plane is the exact plane of the float vertices.
    std::mt19937 rng(61);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::uniform_real_distribution<float> bary(0.0f, 1.0f);
    for (float scale : {1e-6f, 1e-4f, 1e-2f, 1.0f, 1e2f, 1e4f, 1e5f, 1e7f}) {
        int wrong_side_without_offset = 0;
        for (int i = 0; i < 2000; ++i) {
            const Vec3 centre{u(rng) * scale, u(rng) * scale, u(rng) * scale};
            const float size = scale * (i % 2 ? 0.5f : 0.01f);
            const Vec3 v0 = centre + Vec3{u(rng), u(rng), u(rng)} * size;
            const Vec3 v1 = centre + Vec3{u(rng), u(rng), u(rng)} * size;
            const Vec3 v2 = centre + Vec3{u(rng), u(rng), u(rng)} * size;
            const Vec3 n = normalize(cross(v1 - v0, v2 - v0));
            if (!std::isfinite(n.x)) continue;
            float b1 = bary(rng), b2 = bary(rng);
            if (b1 + b2 > 1.0f) b1 = 1.0f - b1, b2 = 1.0f - b2;
            const float b0 = 1.0f - b1 - b2;
            const Vec3 hit = v0 * b0 + v1 * b1 + v2 * b2;
            // Exact plane through v0 with the exact (unnormalised) normal of the float vertices.
            const long double e1[3] = {(long double)v1.x - v0.x, (long double)v1.y - v0.y,
                                       (long double)v1.z - v0.z};
            const long double e2[3] = {(long double)v2.x - v0.x, (long double)v2.y - v0.y,
                                       (long double)v2.z - v0.z};
            const long double ne[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                       e1[0] * e2[1] - e1[1] * e2[0]};
            auto side_of = [&](const Vec3& q) {
                return ((long double)q.x - v0.x) * ne[0] + ((long double)q.y - v0.y) * ne[1] +
                       ((long double)q.z - v0.z) * ne[2];
            };
            wrong_side_without_offset += side_of(hit) > 0 ? 0 : 1;
            for (float side : {1.0f, -1.0f}) {
                const Vec3 q = offset_ray_origin<1>(hit, n * side);
                INFO("scale " << scale << " side " << side << " hit " << hit.x << " " << hit.y
                              << " " << hit.z);
                CHECK(side_of(q) * side > 0);
                // The step is small: at most 256 ulps per coordinate, or 1/65536 near 0.
                for (int k = 0; k < 3; ++k) {
                    CHECK(std::fabs(q[k] - hit[k]) <= std::fabs(hit[k]) * 256 * 1.2e-7f + 1.6e-5f);
                }
            }
        }
        // Without the offset, about half the hit points are on the wrong side: not vacuous.
        CHECK(wrong_side_without_offset > 100);
    }
}

TEMPLATE_LIST_TEST_CASE("packet offset_ray_origin equals the scalar one", "[math][offset]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    std::mt19937 rng(62);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    alignas(64) float p[3][16], n[3][16];
    for (int round = 0; round < 100; ++round) {
        for (int l = 0; l < K; ++l) {
            const float mag = std::pow(10.0f, float(round % 14) - 6.0f);
            const Vec3 nn = normalize(Vec3{u(rng), u(rng), u(rng) + 0.01f});
            for (int k = 0; k < 3; ++k) {
                p[k][l] = u(rng) * mag;
                n[k][l] = nn[k];
            }
        }
        const Vec3v<K> pv{load<K>(p[0]), load<K>(p[1]), load<K>(p[2])};
        const Vec3v<K> nv{load<K>(n[0]), load<K>(n[1]), load<K>(n[2])};
        const Vec3v<K> q = offset_ray_origin<K>(pv, nv);
        for (int l = 0; l < K; ++l) {
            const Vec3 s =
                offset_ray_origin<1>({p[0][l], p[1][l], p[2][l]}, {n[0][l], n[1][l], n[2][l]});
            const Vec3 v = lane(q, l);
            CHECK((v.x == s.x && v.y == s.y && v.z == s.z));
        }
    }
}

TEST_CASE("hit points seen from afar leave their surface: offset_hit_point", "[math][offset]") {
    // A card-like triangle near z = 0.035 seen from ~16 units away: o + t d is off the plane by
    // about 1e-6, beyond 256 ulps of 0.035. Shadow rays straight up must not hit it again.
    GeometryInput in;
    in.triangles = {{{-3, -3, 0.035f}, {3, -3, 0.036f}, {0, 4, 0.0345f}}};
    const Geometry g = Geometry::build(in);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int plain_failures = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3 target{u(rng), -0.5f + 1.5f * u(rng), 0.0f};
        const Vec3 eye{8.0f * u(rng), -12.0f + 2.0f * u(rng), 9.0f + 2.0f * u(rng)};
        const Ray view{eye, target - eye, 0.0f, kInf};
        const Hit h = g.intersect1(view);
        REQUIRE(h.prim == 0);
        const Vec3 n = h.ng.z > 0 ? h.ng : -h.ng; // the side the viewer is on
        const Vec3 up{0.1f * u(rng), 0.1f * u(rng), 1.0f};
        CHECK_FALSE(g.occluded1(Ray{offset_hit_point(view, h.t, n), up, 0.0f, kInf}));
        plain_failures += g.occluded1(Ray{offset_ray_origin<1>(view.at(h.t), n), up, 0.0f, kInf});
    }
    // The coordinate-scaled offset alone does fail here, which is why offset_hit_point exists.
    CHECK(plain_failures > 0);
}
