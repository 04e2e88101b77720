// core/geometry/geometry.h at the edges of packet traversal: packets with one active lane among
// padding, axis-parallel directions with components +0 and -0, unbounded and bounded rays, and
// scenes of one primitive (the BVH root a leaf, seven of the wide root's eight slots unused) or
// two without any triangle. Every lane against the single-ray kernels, and known values.

#include <cmath>
#include <limits>
#include <vector>

#include "core/geometry/geometry.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;

namespace {

struct Scene {
    const char* name;
    GeometryInput in;
};

std::vector<Scene> edge_scenes() {
    std::vector<Scene> s;
    s.push_back({"one box", {}});
    s.back().in.boxes.push_back({Affine::identity(), {2, 2, 2}});
    s.push_back({"one sphere", {}});
    s.back().in.spheres.push_back({Affine::identity(), 1.0f});
    s.push_back({"one triangle across x = 0.25", {}});
    s.back().in.triangles.push_back({{0.25f, -1, -1}, {0.25f, 1, -1}, {0.25f, 0, 1.5f}});
    // Flat in z: its box has lo.z = hi.z = 0, so rays in the plane z = 0 see zero plane offsets.
    s.push_back({"one triangle in the plane z = 0", {}});
    s.back().in.triangles.push_back({{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}});
    s.push_back({"a box and a sphere, no triangles", {}});
    s.back().in.boxes.push_back({Affine::translate({-2, 0, 0}), {1, 1, 1}});
    s.back().in.spheres.push_back({Affine::translate({2, 0, 0}), 0.5f});
    return s;
}

/// Every direction whose components are 1, -1, 0 or -0 (not all zero), and the two of the
/// glass-block optics test.
std::vector<Vec3> edge_directions() {
    const float c[4] = {1.0f, -1.0f, 0.0f, -0.0f};
    std::vector<Vec3> dirs;
    for (float x : c)
        for (float y : c)
            for (float z : c)
                if (x != 0.0f || y != 0.0f || z != 0.0f) dirs.push_back({x, y, z});
    dirs.push_back({1.0f, 0.95f, 0.0f});
    dirs.push_back({1.0f, 0.3f, 0.0f});
    return dirs;
}

std::vector<Ray> edge_rays() {
    const Vec3 origins[] = {{0, 0, 0},    {-3, 0.25f, 0}, {3, -0.5f, 0}, {0.5f, 3, 0},
                            {0, 0, 0.5f}, {5, 5, 5},      {-2, 0, 0},    {2.1f, 0.1f, -0.0f}};
    const float tmaxes[] = {kInf, 10.0f, 0.5f};
    std::vector<Ray> rays;
    for (const Vec3& o : origins)
        for (const Vec3& d : edge_directions())
            for (float tmax : tmaxes) rays.push_back({o, d, 0.0f, tmax});
    return rays;
}

/// A lane that must not matter: the kernels get it with its active bit clear.
Ray padding(int kind) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    switch (kind % 5) {
    case 0:
        return {{0, 0, 0}, {0, 0, 1}, 1.0f, 0.0f}; // a stream's padding
    case 1:
        return {{nan, nan, nan}, {1, 1, 1}, 0.0f, 0.0f}; // octant regrouping's padding
    case 2:
        return {{0, 0, 0}, {-1, -1, -1}, 0.0f, kInf}; // another octant, would hit
    case 3:
        return {{0, 0, 0}, {0, 0, 0}, 0.0f, kInf}; // no direction
    default:
        return {{1e30f, -1e30f, 0}, {0, -0.0f, 0}, nan, nan}; // nothing finite
    }
}

/// The packet holding `ray` in lane `l` and padding elsewhere.
template <int K>
RayK<K> packet_with(const Ray& ray, int l, int salt) {
    RayStream s;
    for (int i = 0; i < K; ++i) s.push(i == l ? ray : padding(i + salt));
    return s.packet<K>(0);
}

template <int K>
void check_lane(const Geometry& g, const Ray& ray, const HitK<K>& h, const vbool<K>& occ, int l) {
    const Hit one = g.intersect1(ray);
    INFO("ray " << ray.org.x << ' ' << ray.org.y << ' ' << ray.org.z << " dir " << ray.dir.x << ' '
                << ray.dir.y << ' ' << ray.dir.z << " signbits " << std::signbit(ray.dir.x)
                << std::signbit(ray.dir.y) << std::signbit(ray.dir.z) << " tmax " << ray.tmax
                << " lane " << l);
    CHECK(lane(h.prim, l) == one.prim);
    if (one.prim >= 0) {
        CHECK(lane(h.kind, l) == one.kind);
        CHECK(lane(h.t, l) == one.t);
        CHECK(lane(h.ng.x, l) == Approx(one.ng.x).margin(1e-6));
        CHECK(lane(h.ng.y, l) == Approx(one.ng.y).margin(1e-6));
        CHECK(lane(h.ng.z, l) == Approx(one.ng.z).margin(1e-6));
    } else {
        CHECK(lane(h.t, l) == ray.tmax);
    }
    CHECK(lane(occ, l) == g.occluded1(ray));
    CHECK(g.occluded1(ray) == (one.prim >= 0));
}

} // namespace

TEMPLATE_LIST_TEST_CASE("packets of one active lane among padding equal the single-ray kernels",
                        "[geometry][traversal][packet]", PacketWidths) {
    constexpr int K = TestType::value;
    const std::vector<Ray> rays = edge_rays();
    int hits = 0;
    for (const Scene& scene : edge_scenes()) {
        INFO(scene.name);
        const Geometry g = Geometry::build(scene.in);
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const int l = int(i % std::size_t(K));
            const RayK<K> p = packet_with<K>(rays[i], l, int(i));
            const vbool<K> active = lane_mask<K>(1u << l);
            const HitK<K> h = g.intersect<K>(p, active);
            const vbool<K> occ = g.occluded<K>(p, active);
            CHECK(movemask(occ & !active) == 0u);
            check_lane<K>(g, rays[i], h, occ, l);
            hits += lane(h.prim, l) >= 0;
        }
    }
    CHECK(hits > 300);
}

TEMPLATE_LIST_TEST_CASE("packets of one ray in every lane equal the single-ray kernels",
                        "[geometry][traversal][packet]", PacketWidths) {
    constexpr int K = TestType::value;
    const std::vector<Ray> rays = edge_rays();
    for (const Scene& scene : edge_scenes()) {
        INFO(scene.name);
        const Geometry g = Geometry::build(scene.in);
        for (const Ray& r : rays) {
            RayStream s;
            for (int i = 0; i < K; ++i) s.push(r);
            const vbool<K> active = s.active<K>(0);
            const HitK<K> h = g.intersect<K>(s.packet<K>(0), active);
            const vbool<K> occ = g.occluded<K>(s.packet<K>(0), active);
            for (int l = 0; l < K; ++l) check_lane<K>(g, r, h, occ, l);
        }
    }
}

TEMPLATE_LIST_TEST_CASE("one box: known hits and misses of axis-parallel rays, one lane active",
                        "[geometry][traversal][packet]", PacketWidths) {
    constexpr int K = TestType::value;
    GeometryInput in;
    in.boxes.push_back({Affine::identity(), {2, 2, 2}});
    const Geometry g = Geometry::build(in);
    struct Case {
        Ray ray;
        float t; // kInf: a miss
        Vec3 ng;
    };
    const Case cases[] = {
        // From the centre out through each face, with the other components +0 or -0.
        {{{0, 0, 0}, {1, 0, 0}, 0, kInf}, 1.0f, {1, 0, 0}},
        {{{0, 0, 0}, {1, -0.0f, -0.0f}, 0, kInf}, 1.0f, {1, 0, 0}},
        {{{0, 0, 0}, {-0.0f, 1, 0}, 0, kInf}, 1.0f, {0, 1, 0}},
        {{{0, 0, 0}, {0, 0, -1}, 0, kInf}, 1.0f, {0, 0, -1}},
        // The glass block's shallow ray leaving through x = 1.
        {{{0, 0, 0}, {1, 0.3f, 0}, 0, kInf}, 1.0f, {1, 0, 0}},
        // From outside onto a face.
        {{{-3, 0.25f, 0}, {1, 0, 0}, 0, kInf}, 2.0f, {-1, 0, 0}},
        {{{0.5f, 3, -0.0f}, {0, -1, 0}, 0, kInf}, 2.0f, {0, 1, 0}},
        // Misses: pointing away, beside the box, and short of it.
        {{{3, -0.5f, 0}, {1, 0, 0}, 0, kInf}, kInf, {}},
        {{{5, 5, 5}, {1, 0, 0}, 0, kInf}, kInf, {}},
        {{{5, 5, 5}, {0, 1, 0}, 0, kInf}, kInf, {}},
        {{{-3, 2, 0}, {1, 0, 0}, 0, kInf}, kInf, {}},
        {{{-3, 0.25f, 0}, {1, 0, 0}, 0, 1.5f}, kInf, {}},
    };
    for (const Case& c : cases) {
        INFO("ray " << c.ray.org.x << ' ' << c.ray.org.y << ' ' << c.ray.org.z << " dir "
                    << c.ray.dir.x << ' ' << c.ray.dir.y << ' ' << c.ray.dir.z);
        const Hit one = g.intersect1(c.ray);
        for (int l = 0; l < K; l += 3) {
            const RayK<K> p = packet_with<K>(c.ray, l, l);
            const vbool<K> active = lane_mask<K>(1u << l);
            const HitK<K> h = g.intersect<K>(p, active);
            const vbool<K> occ = g.occluded<K>(p, active);
            if (c.t == kInf) {
                CHECK(one.prim == -1);
                CHECK(lane(h.prim, l) == -1);
                CHECK(lane(h.t, l) == c.ray.tmax);
                CHECK_FALSE(lane(occ, l));
            } else {
                CHECK(one.prim == 0);
                CHECK(one.t == Approx(c.t));
                CHECK(lane(h.prim, l) == 0);
                CHECK(lane(h.kind, l) == int(PrimKind::box));
                CHECK(lane(h.t, l) == Approx(c.t));
                CHECK(lane(h.ng.x, l) == Approx(c.ng.x).margin(1e-6));
                CHECK(lane(h.ng.y, l) == Approx(c.ng.y).margin(1e-6));
                CHECK(lane(h.ng.z, l) == Approx(c.ng.z).margin(1e-6));
                CHECK(lane(occ, l));
            }
        }
    }
}

TEST_CASE("unused slots of the wide tree are never entered, whatever the ray's tmax and signs",
          "[geometry][traversal]") {
    // A ray that misses the scene's bounds tests no primitive; one that hits the only primitive
    // tests it once. An unused slot of the wide root that a ray entered would count a primitive.
    for (const Scene& scene : edge_scenes()) {
        INFO(scene.name);
        const Geometry g = Geometry::build(scene.in);
        const AABB b = g.bounds();
        for (const Ray& r : edge_rays()) {
            INFO("ray " << r.org.x << ' ' << r.org.y << ' ' << r.org.z << " dir " << r.dir.x << ' '
                        << r.dir.y << ' ' << r.dir.z << " tmax " << r.tmax);
            const bvh::TraversalStats s = g.count1(r);
            CHECK(s.node_visits == 1); // the wide root only: every tree here fits in it
            // Rays from beyond the bounds pointing away from them on some axis miss the bounds.
            bool away = false;
            for (int k = 0; k < 3; ++k)
                away = away || (r.org[k] > b.hi[k] && !(r.dir[k] < 0.0f)) ||
                       (r.org[k] < b.lo[k] && !(r.dir[k] > 0.0f));
            if (away) CHECK(s.prim_tests == 0);
            const std::size_t prims =
                scene.in.boxes.size() + scene.in.spheres.size() + scene.in.triangles.size();
            CHECK(s.prim_tests <= prims);
        }
    }
}

TEST_CASE("streams whose rays leave a lone box in several octants", "[geometry][traversal]") {
    // The glass block's rays after their first bounce: one reflected back (-x), one out (+x),
    // neither hitting anything more when aimed away; traced as a stream, regrouped by octant.
    for (const Scene& scene : edge_scenes()) {
        INFO(scene.name);
        const Geometry g = Geometry::build(scene.in);
        RayStream rays;
        for (const Vec3& d : edge_directions()) {
            rays.push(Ray{{0.999f, 0.95f, 0}, d, 1e-3f, kInf});
            rays.push(Ray{{3, 3, 0}, d, 0.0f, kInf});
        }
        HitStream hits;
        g.intersect(rays, hits);
        std::vector<std::uint8_t> occ;
        g.occluded(rays, occ);
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const Hit one = g.intersect1(rays.ray(i));
            INFO("ray " << i);
            CHECK(hits.prim[i] == one.prim);
            if (one.prim >= 0) CHECK(hits.t[i] == one.t);
            CHECK(bool(occ[i]) == g.occluded1(rays.ray(i)));
        }
    }
}
