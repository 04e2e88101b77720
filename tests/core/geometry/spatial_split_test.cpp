// Spatial splits (bvh::Config::spatial_splits) change the tree, never an answer: every kernel
// on a tree with split triangles gives the closest hit (t, primitive, kind, u, v and normal,
// bit for bit) and the any-hit answer of the unsplit tree, on the random-ray suites, a scene of
// long overlapping slivers with a triangle spanning it, axis-aligned and degenerate triangles,
// and a triangle with a huge coordinate.

#include <cstring>
#include <random>

#include "core/geometry/geometry.h"
#include "tests/support/random_geometry.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;
using pips::test::random_rays;
using pips::test::random_scene;

namespace {

struct Scene {
    const char* name;
    GeometryInput in;
};

std::vector<Scene> spatial_scenes() {
    std::vector<Scene> s;
    s.push_back({"random soup of every kind", random_scene(3, 400, 6)});
    // Slivers from one random point to another inside the cube, overlapping everywhere: the
    // case spatial splits are for. With shapes beside them (never split).
    GeometryInput slivers = random_scene(4, 200, 3);
    std::mt19937 rng(44);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), w(0.01f, 0.06f);
    for (int i = 0; i < 300; ++i) {
        const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
        slivers.triangles.push_back({a, b, b + Vec3{w(rng), w(rng), w(rng)}});
    }
    // One triangle spanning the whole scene, and axis-aligned ones through it.
    slivers.triangles.push_back({{-1.2f, -1.2f, -0.3f}, {1.2f, -1.1f, 0.4f}, {0.1f, 1.3f, 0.1f}});
    slivers.triangles.push_back({{-1, -1, 0.25f}, {1, -1, 0.25f}, {0, 1, 0.25f}});
    slivers.triangles.push_back({{0.5f, -1, -1}, {0.5f, 1, -1}, {0.5f, 0, 1}});
    slivers.triangles.push_back({{-1, 0.1f, -1}, {1, 0.1f, 1}, {1, 0.1f, -1}});
    // Degenerate: collinear along a diagonal, and two equal vertices.
    slivers.triangles.push_back({{-1, -1, -1}, {0, 0, 0}, {1, 1, 1}});
    slivers.triangles.push_back({{-1, 1, 0}, {-1, 1, 0}, {1, -1, 0.5f}});
    s.push_back({"slivers, a scene-spanning triangle, axis-aligned and degenerate ones",
                 std::move(slivers)});
    // A huge coordinate: the root's box is huge, and clipping must not overflow.
    GeometryInput huge = random_scene(5, 300, 2);
    huge.triangles.push_back({{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0.1f}, {1e30f, 0.3f, -0.2f}});
    huge.triangles.push_back({{-3e38f, -0.2f, 0.3f}, {3e38f, 0.2f, 0.3f}, {0, 3e38f, 0.35f}});
    s.push_back({"triangles with huge coordinates", std::move(huge)});
    return s;
}

struct Pair {
    Geometry plain, split;
    bvh::BuildReport plain_report, split_report;
};

Pair build_pair(const GeometryInput& in, int max_leaf) {
    bvh::Config off, on;
    off.spatial_splits = false;
    on.spatial_splits = true;
    off.max_leaf_size = on.max_leaf_size = max_leaf;
    Pair p;
    p.plain = Geometry::build(in, off, &p.plain_report);
    p.split = Geometry::build(in, on, &p.split_report);
    return p;
}

bool same_bits(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

/// Closest hits equal bit for bit; a tie (equal t, another primitive) is counted apart.
bool same_hit(const Hit& a, const Hit& b, int& ties) {
    if (a.prim != b.prim || a.kind != b.kind) {
        if (a.prim >= 0 && b.prim >= 0 && a.t == b.t) return ++ties, true;
        return false;
    }
    if (a.prim < 0) return true;
    return same_bits(a.t, b.t) && same_bits(a.u, b.u) && same_bits(a.v, b.v) &&
           same_bits(a.ng.x, b.ng.x) && same_bits(a.ng.y, b.ng.y) && same_bits(a.ng.z, b.ng.z);
}

} // namespace

TEST_CASE("spatial splits: single rays hit what the unsplit tree hits", "[geometry][spatial]") {
    for (const Scene& scene : spatial_scenes())
        for (const int max_leaf : {8, 2}) {
            INFO(scene.name << ", leaves of up to " << max_leaf);
            const Pair p = build_pair(scene.in, max_leaf);
            CHECK(p.plain_report.duplicates == 0);
            CHECK(p.split_report.primitives == p.plain_report.primitives);
            CHECK(p.split_report.references ==
                  p.split_report.primitives + p.split_report.duplicates);
            CHECK(p.split_report.references <=
                  p.split_report.primitives + p.split_report.primitives / 5);
            CHECK(p.split.triangle_count() == p.plain.triangle_count());
            CHECK(p.split.shape_count() == p.plain.shape_count());
            if (scene.name[0] == 's') CHECK(p.split_report.duplicates > 0);
            const auto rays = random_rays(91 + std::uint32_t(max_leaf), 100000);
            int mismatches = 0, occlusion_mismatches = 0, ties = 0, hits = 0;
            for (const Ray& r : rays) {
                const Hit want = p.plain.intersect1(r);
                const Hit got = p.split.intersect1(r);
                hits += want.prim >= 0;
                mismatches += !same_hit(want, got, ties);
                occlusion_mismatches += p.plain.occluded1(r) != p.split.occluded1(r);
            }
            INFO(hits << " hits, " << ties << " ties of " << rays.size() << " rays");
            CHECK(mismatches == 0);
            CHECK(occlusion_mismatches == 0);
            CHECK(ties < 10);
            CHECK(hits > int(rays.size()) / 4);
        }
}

TEMPLATE_LIST_TEST_CASE("spatial splits: packets and streams hit what the unsplit tree hits",
                        "[geometry][spatial]", PacketWidths) {
    constexpr int K = TestType::value;
    for (const Scene& scene : spatial_scenes()) {
        INFO(scene.name);
        const Pair p = build_pair(scene.in, 8);
        // Random rays (packets of mixed octants go one ray at a time) and coherent grids from
        // one origin and from K origins toward one point, as camera and shadow rays are.
        std::vector<Ray> rays = random_rays(17, 50000);
        for (int y = 0; y < 128; ++y)
            for (int x = 0; x < 128; ++x) {
                rays.push_back({{0, 0, 4}, {(x - 64) / 64.0f, (y - 64) / 64.0f, -2.0f}, 0, kInf});
                const Vec3 o{(x - 64) / 48.0f, (y - 64) / 48.0f, -3.0f};
                rays.push_back({o, Vec3{0.3f, -0.2f, 5.0f} - o, 0.0f, 1.0f});
            }
        RayStream stream;
        for (const Ray& r : rays) stream.push(r);
        int mismatches = 0, occlusion_mismatches = 0, ties = 0;
        for (std::size_t i = 0; i < stream.size(); i += K) {
            const vbool<K> active = stream.active<K>(i) & first_lanes<K>(K - int(i / K) % 3);
            const RayK<K> packet = stream.packet<K>(i);
            const HitK<K> a = p.plain.intersect<K>(packet, active);
            const HitK<K> b = p.split.intersect<K>(packet, active);
            const vbool<K> oa = p.plain.occluded<K>(packet, active);
            const vbool<K> ob = p.split.occluded<K>(packet, active);
            for (int l = 0; l < K; ++l) {
                if (!lane(active, l)) continue;
                auto hit_of = [l](const HitK<K>& h) {
                    Hit one;
                    one.t = lane(h.t, l), one.u = lane(h.u, l), one.v = lane(h.v, l);
                    one.prim = lane(h.prim, l), one.kind = lane(h.kind, l);
                    one.ng = {lane(h.ng.x, l), lane(h.ng.y, l), lane(h.ng.z, l)};
                    return one;
                };
                mismatches += !same_hit(hit_of(a), hit_of(b), ties);
                occlusion_mismatches += lane(oa, l) != lane(ob, l);
            }
        }
        HitStream sa, sb;
        std::vector<std::uint8_t> occ_a, occ_b;
        p.plain.intersect(stream, sa);
        p.split.intersect(stream, sb);
        p.plain.occluded(stream, occ_a);
        p.split.occluded(stream, occ_b);
        int stream_mismatches = 0;
        for (std::size_t i = 0; i < stream.size(); ++i) {
            const bool same_prim = sa.prim[i] == sb.prim[i] && sa.kind[i] == sb.kind[i];
            stream_mismatches += !(same_prim ? same_bits(sa.t[i], sb.t[i]) : sa.t[i] == sb.t[i]);
            stream_mismatches += occ_a[i] != occ_b[i];
        }
        INFO(ties << " ties");
        CHECK(mismatches == 0);
        CHECK(occlusion_mismatches == 0);
        CHECK(stream_mismatches == 0);
        CHECK(ties < 10);
    }
}
