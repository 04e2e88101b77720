// core/geometry/geometry.h: every kernel against brute force, watertight meshes, spawned rays at
// every scale, and the degenerate rays and primitives that must not break traversal.

#include <cmath>
#include <limits>
#include <random>

#include "core/geometry/geometry.h"
#include "core/math/offset.h"
#include "tests/support/brute_force.h"
#include "tests/support/random_geometry.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;
using pips::test::random_rays;
using pips::test::random_scene;

namespace {

bool same_hit(const Hit& a, const Hit& b) {
    if (a.prim < 0 || b.prim < 0) return a.prim == b.prim;
    // Exact: the kernels and the oracle run the same arithmetic. Equal t on different primitives
    // is a tie (two surfaces through one point), which either may report.
    return a.t == b.t && (a.prim == b.prim && a.kind == b.kind);
}

} // namespace

TEST_CASE("single-ray kernels equal brute force on random scenes of every kind",
          "[geometry][traversal]") {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
        const GeometryInput in = random_scene(seed, 150, 6);
        bvh::Config config;
        config.max_leaf_size = seed % 2 ? 8 : 3;
        const Geometry g = Geometry::build(in, config);
        const auto rays = random_rays(seed * 77, 250000); // 1M rays over the four scenes
        int mismatches = 0, hits = 0, ties = 0;
        for (const Ray& r : rays) {
            const Hit want = pips::test::brute_force_hit(in, r);
            const Hit got = g.intersect1(r);
            hits += want.prim >= 0;
            if (!same_hit(want, got)) {
                if (want.prim >= 0 && got.prim >= 0 && want.t == got.t)
                    ++ties;
                else
                    ++mismatches;
            }
            CHECK(g.occluded1(r) == (want.prim >= 0));
            if (got.prim >= 0) {
                CHECK(std::isfinite(got.t));
                CHECK(std::fabs(length(got.ng) - 1.0f) < 1e-5f);
            }
        }
        INFO("seed " << seed << ": " << hits << " hits of " << rays.size() << ", " << ties
                     << " ties");
        CHECK(mismatches == 0);
        CHECK(ties < 10);
        CHECK(hits > int(rays.size()) / 4);
    }
}

TEMPLATE_LIST_TEST_CASE("packet kernels equal the single-ray kernel lane by lane",
                        "[geometry][traversal]", PacketWidths) {
    constexpr int K = TestType::value;
    const GeometryInput in = random_scene(9, 300, 8);
    const Geometry g = Geometry::build(in);
    // Coherent packets (a pinhole grid: one origin), incoherent ones (random rays), coherent
    // ones with K origins (a grid of origins aimed at one point, as shadow rays to a light are),
    // and axis-parallel packets on the grid lines x, y = k / 16, where boxes share faces.
    std::vector<Ray> rays = random_rays(91, 100000);
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x)
            rays.push_back({{0, 0, 4}, {(x - 64) / 64.0f, (y - 64) / 64.0f, -2.0f}, 0.0f, kInf});
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) {
            const Vec3 o{(x - 64) / 48.0f, (y - 64) / 48.0f, -3.0f};
            rays.push_back({o, Vec3{0.3f, -0.2f, 5.0f} - o, 0.0f, 1.0f});
        }
    // Half of them with -0 components: their reciprocals are -inf-like, their octant negative.
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const float zero = (x / 2 + y) % 2 ? -0.0f : 0.0f;
            rays.push_back(
                {{(x - 32) / 16.0f, (y - 32) / 16.0f, 3.0f}, {zero, zero, -1}, 0.0f, kInf});
        }
    RayStream stream;
    for (const Ray& r : rays) stream.push(r);
    int mismatches = 0;
    for (std::size_t i = 0; i < stream.size(); i += K) {
        const vbool<K> active = stream.active<K>(i) & first_lanes<K>(K - int(i / K) % 3);
        const HitK<K> h = g.intersect<K>(stream.packet<K>(i), active);
        const vbool<K> occ = g.occluded<K>(stream.packet<K>(i), active);
        for (int l = 0; l < K; ++l) {
            if (!lane(active, l)) {
                CHECK_FALSE(lane(occ, l));
                continue;
            }
            const Hit one = g.intersect1(stream.ray(i + std::size_t(l)));
            Hit lane_hit;
            lane_hit.t = lane(h.t, l), lane_hit.prim = lane(h.prim, l),
            lane_hit.kind = lane(h.kind, l);
            if (!same_hit(one, lane_hit)) ++mismatches;
            if (one.prim >= 0 && lane_hit.prim >= 0) {
                CHECK(lane(h.ng.x, l) == Approx(one.ng.x).margin(1e-6));
                CHECK(lane(h.u, l) == Approx(one.u).margin(1e-6));
            }
            CHECK(lane(occ, l) == (one.prim >= 0));
        }
    }
    CHECK(mismatches == 0);
}

TEST_CASE("the stream kernels fill hit and occlusion arrays", "[geometry][traversal]") {
    const GeometryInput in = random_scene(5, 100, 3);
    const Geometry g = Geometry::build(in);
    RayStream stream;
    for (const Ray& r : random_rays(55, 1001)) stream.push(r);
    HitStream hits;
    std::vector<std::uint8_t> occluded;
    g.intersect(stream, hits);
    g.occluded(stream, occluded);
    REQUIRE(hits.t.size() == stream.padded_size());
    for (std::size_t i = 0; i < stream.padded_size(); ++i) {
        if (i >= stream.size()) {
            CHECK(hits.prim[i] == -1);
            CHECK(occluded[i] == 0);
            continue;
        }
        const Hit one = g.intersect1(stream.ray(i));
        CHECK(hits.prim[i] == one.prim);
        CHECK(occluded[i] == (one.prim >= 0 ? 1 : 0));
    }
}

TEST_CASE("ranged stream calls cover exactly their rays", "[geometry][traversal]") {
    const GeometryInput in = random_scene(6, 100, 3);
    const Geometry g = Geometry::build(in);
    RayStream stream;
    stream.reserve(1001);
    for (const Ray& r : random_rays(66, 1001)) stream.push(r);
    HitStream whole, parts;
    std::vector<std::uint8_t> occ_whole, occ_parts(stream.padded_size(), 0);
    g.intersect(stream, whole);
    g.occluded(stream, occ_whole);
    parts.resize(stream.padded_size());
    // Two "threads": [0, 512) and [512, size), then one range that ends inside a packet.
    g.intersect(stream, 0, 512, parts);
    g.intersect(stream, 512, stream.size(), parts);
    g.occluded(stream, 0, 512, occ_parts);
    g.occluded(stream, 512, stream.size(), occ_parts);
    for (std::size_t i = 0; i < stream.size(); ++i) {
        CHECK(parts.prim[i] == whole.prim[i]);
        CHECK(parts.t[i] == whole.t[i]);
        CHECK(occ_parts[i] == occ_whole[i]);
    }
    HitStream partial;
    partial.resize(stream.padded_size());
    g.intersect(stream, 0, 20, partial);
    for (std::size_t i = 0; i < 32; ++i) CHECK(partial.prim[i] == (i < 20 ? whole.prim[i] : -1));
}

TEST_CASE("rays from inside closed meshes never escape through shared edges or vertices",
          "[geometry][watertight]") {
    // A finely tessellated sphere: near the poles its triangles are long and thin fans.
    GeometryInput in;
    const int rings = 96, segments = 192;
    auto vertex = [&](int ring, int seg) {
        const float theta = 3.14159265f * float(ring) / float(rings);
        const float phi = 6.2831853f * float(seg % segments) / float(segments);
        return Vec3{std::sin(theta) * std::cos(phi), std::cos(theta),
                    std::sin(theta) * std::sin(phi)};
    };
    std::vector<Vec3> verts;
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            const Vec3 a = vertex(r, s), b = vertex(r + 1, s), c = vertex(r + 1, s + 1),
                       d = vertex(r, s + 1);
            if (r > 0) in.triangles.push_back({a, b, d});
            if (r < rings - 1) in.triangles.push_back({b, c, d});
            verts.push_back(a);
        }
    }
    const Geometry g = Geometry::build(in);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-0.3f, 0.3f);
    int escaped = 0, total = 0;
    RayStream stream;
    for (std::size_t i = 0; i < in.triangles.size(); i += 3) {
        const TriangleInput& t = in.triangles[i];
        // Aim at a vertex and at the midpoints of two edges, from points inside.
        for (const Vec3& target : {t.v0, (t.v0 + t.v1) * 0.5f, (t.v1 + t.v2) * 0.5f}) {
            const Vec3 o{u(rng), u(rng), u(rng)};
            const Ray r{o, target - o, 0.0f, kInf};
            ++total;
            escaped += g.intersect1(r).prim < 0 ? 1 : 0;
            escaped += g.occluded1(r) ? 0 : 1;
            stream.push(r);
        }
    }
    HitStream hits;
    g.intersect(stream, hits);
    for (std::size_t i = 0; i < stream.size(); ++i) escaped += hits.prim[i] < 0 ? 1 : 0;
    INFO(total << " rays");
    CHECK(total > 10000);
    CHECK(escaped == 0);
}

TEST_CASE("spawned rays never re-hit their own surface, from 1e-3 to 1e6 from the origin",
          "[geometry][offset]") {
    std::mt19937 rng(8);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (float distance : {1e-3f, 1.0f, 1e2f, 1e4f, 1e6f}) {
        // A tilted square of size ~distance / 10 at `distance` from the origin, and a parallel
        // square above it, 5% of the size away: the true next hit. (Within 1/32 of the origin
        // the offset is a fixed 1/65536 along the normal, so gaps must exceed that there.)
        const float size = std::max(distance * 0.1f, 1e-3f);
        const Vec3 c = normalize(Vec3{1, 0.7f, 0.4f}) * distance;
        const Vec3 n = normalize(Vec3{0.3f, 1, 0.2f});
        Vec3 t, b;
        orthonormal_basis(n, t, b);
        GeometryInput in;
        for (float lift : {0.0f, 0.05f}) {
            const Vec3 o = c + n * (lift * size);
            const Vec3 p0 = o - t * size - b * size, p1 = o + t * size - b * size,
                       p2 = o + t * size + b * size, p3 = o - t * size + b * size;
            in.triangles.push_back({p0, p1, p2});
            in.triangles.push_back({p0, p2, p3});
        }
        const Geometry g = Geometry::build(in);
        int self_hits = 0, missed_next = 0;
        for (int i = 0; i < 5000; ++i) {
            // Start between the squares, aim at the lower one, spawn from the hit.
            const Vec3 target = c + t * (u(rng) * size * 0.9f) + b * (u(rng) * size * 0.9f);
            const Vec3 start = target + n * (0.02f * size) + t * (u(rng) * size * 0.02f);
            const Ray down{start, target - start, 0.0f, kInf};
            const Hit h = g.intersect1(down);
            REQUIRE(h.prim >= 0);
            const Vec3 p = down.at(h.t);
            const Vec3 ng = dot(h.ng, down.dir) > 0 ? -h.ng : h.ng;
            const Vec3 spawn = offset_ray_origin<1>(p, ng);
            // Away from the surface (grazing ones included): never the same triangle again.
            const Vec3 dir = normalize(ng + t * (u(rng) * 3.0f));
            const Hit next = g.intersect1(Ray{spawn, dir, 0.0f, kInf});
            self_hits += (next.prim == h.prim && next.prim >= 0 && next.t < size * 1e-3f) ? 1 : 0;
            // Straight up: the upper square, 5% of the size away.
            const Hit up = g.intersect1(Ray{spawn, ng, 0.0f, kInf});
            missed_next += (up.prim == 2 || up.prim == 3) ? 0 : 1;
        }
        INFO("distance " << distance);
        CHECK(self_hits == 0);
        CHECK(missed_next == 0);
    }
}

TEST_CASE("degenerate rays and primitives: no crash, no NaN, the documented result",
          "[geometry][degenerate]") {
    GeometryInput in = random_scene(3, 50, 2);
    // Zero-area triangles: a point and a line.
    in.triangles.push_back({{0.1f, 0.1f, 0.1f}, {0.1f, 0.1f, 0.1f}, {0.1f, 0.1f, 0.1f}});
    in.triangles.push_back({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});
    // A triangle with a NaN vertex is dropped by the build.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    in.triangles.push_back({{nan, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    const Geometry g = Geometry::build(in);
    CHECK(g.triangle_count() == in.triangles.size() - 1);
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<Ray> bad = {
        {{nan, 0, 0}, {0, 0, 1}, 0, inf}, {{0, 0, 0}, {nan, 0, 1}, 0, inf},
        {{0, 0, 0}, {0, 0, 0}, 0, inf},   {{inf, 0, 0}, {-1, 0, 0}, 0, inf},
        {{0, 0, -5}, {0, 0, 1}, 0, nan},  {{0, 0, -5}, {0, 0, 1}, nan, inf},
        {{0, 0, -5}, {0, 0, 1}, 3, 1},    {{0, 0, -5}, {inf, 0, 1}, 0, inf}};
    for (const Ray& r : bad) {
        const Hit h = g.intersect1(r);
        CHECK(h.prim == -1);
        CHECK_FALSE(g.occluded1(r));
    }
    // Rays along the line of the degenerate triangle and through the point: no hit on them.
    const Hit along = g.intersect1(Ray{{-1, -1, -1}, {1, 1, 1}, 0, inf});
    if (along.prim >= 0) CHECK(std::isfinite(along.t));
    // Packets with the bad rays in some lanes: the good lanes are unaffected.
    RayStream stream;
    for (int i = 0; i < 16; ++i)
        stream.push(i % 2 ? bad[std::size_t(i / 2) % bad.size()]
                          : Ray{{0, 0, -5}, {0.01f * float(i), 0, 1}, 0, inf});
    HitStream hits;
    g.intersect(stream, hits);
    for (std::size_t i = 0; i < 16; ++i) {
        if (i % 2)
            CHECK(hits.prim[i] == -1);
        else
            CHECK(hits.prim[i] == g.intersect1(stream.ray(i)).prim);
        CHECK_FALSE(std::isnan(hits.t[i]));
    }
    // An empty geometry hits nothing.
    const Geometry empty = Geometry::build({});
    CHECK(empty.intersect1(Ray{{0, 0, 0}, {0, 0, 1}, 0, inf}).prim == -1);
    CHECK_FALSE(empty.occluded1(Ray{{0, 0, 0}, {0, 0, 1}, 0, inf}));
}
