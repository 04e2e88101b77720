// Geometry of huge and tiny magnitudes (core/math/vec3.h normalize_scaled and
// cross_direction, core/geometry/sphere.h, core/geometry/triangle.h): finite answers where the
// plain formulas overflow or underflow, and bit-identical ones where they do not.

#include <cmath>
#include <limits>
#include <vector>

#include "core/geometry/cylinder.h"
#include "core/geometry/shapes.h"
#include "core/geometry/sphere.h"
#include "core/geometry/triangle.h"
#include "core/math/offset.h"
#include "core/math/vec3.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;

TEST_CASE("normalize_scaled gives unit vectors of any magnitude, normalize's bits otherwise",
          "[math][extreme]") {
    // The plain normalize gives 0 or NaN for all of these (|v|^2 overflows or underflows).
    for (float scale : {1e30f, 1e-30f, 3e37f, 1e-36f}) {
        const Vec3 n = normalize_scaled(Vec3{3, 0, 4} * scale);
        INFO("scale " << scale);
        CHECK(n.x == Approx(0.6f));
        CHECK(n.z == Approx(0.8f));
    }
    const Vec3 v{0.3f, -1.7f, 2.9f};
    const Vec3 a = normalize_scaled(v), b = normalize(v);
    CHECK((a.x == b.x && a.y == b.y && a.z == b.z));
    const Vec3 c = cross_direction(Vec3{1e20f, 0, 0}, Vec3{0, 1e20f, 0});
    CHECK(std::isfinite(c.z));
    CHECK(c.z > 0);
    CHECK(c.x == 0);
}

TEST_CASE("a sphere of radius 1e30 is hit from inside and outside", "[geometry][extreme]") {
    Ray inside{{0, 0, 5}, {0, 0, -1}, 0.0f, kInf};
    const ShapeSpan<1> s = intersect_sphere<1>(inside, {0, 0, 0}, 1e30f);
    REQUIRE(s.hit);
    CHECK(s.t1 == Approx(1e30f));
    CHECK(s.t0 == Approx(-1e30f));
    // Its top is the plane y = 0, to within float's resolution at 1e30 (about 7e22): a ray from
    // 2 above meets it within that of its origin, with a finite normal pointing up.
    Ray above{{0, 2, 0}, {0, -1, 0}, 0.0f, kInf};
    const ShapeSpan<1> g = intersect_sphere<1>(above, {0, -1e30f, 0}, 1e30f);
    REQUIRE(g.hit);
    CHECK(std::fabs(g.t0) <= 1e23f);
    CHECK(std::isfinite(normalize_scaled(g.n0).y));
    CHECK(normalize_scaled(g.n0).y == Approx(1.0f));
    // An ordinary sphere's roots are unchanged: radius 0.5 and 1 give t exactly.
    Ray r{{0, 0, 5}, {0, 0, -1}, 0.0f, kInf};
    CHECK(intersect_sphere<1>(r, {0, 0, 0}, 0.5f).t0 == 4.5f);
    CHECK(intersect_sphere<1>(r, {0, 0, 0}, 1.0f).t0 == 4.0f);
}

TEST_CASE("triangles 1e20 and 1e-30 across are hit at a finite t", "[geometry][extreme]") {
    for (float scale : {1e20f, 1e30f, 1e-30f}) {
        INFO("scale " << scale);
        const Vec3 v0 = Vec3{-1, -1, 0} * scale, v1 = Vec3{1, -1, 0} * scale,
                   v2 = Vec3{0, 1, 0} * scale;
        const Ray ray{Vec3{0.1f, 0.1f, 2} * scale, {0, 0, -1}, 0.0f, kInf};
        const TriangleHit<1> h = intersect_triangle<1>(TriangleRay<1>(ray), true, v0, v1, v2);
        REQUIRE(h.hit);
        CHECK(h.t == Approx(2 * scale));
        CHECK(h.u >= 0);
        CHECK(h.v >= 0);
        CHECK(h.u + h.v <= 1);
        const Vec3 n = normalize_scaled(triangle_normal({v0, v1, v2}));
        CHECK(n.z == Approx(1.0f));
    }
}

namespace {

/// K copies of lane-wise rays, for the packet twin of a scalar test.
template <int K>
RayK<K> packet_of(const std::vector<Ray>& rays) {
    alignas(64) float v[6][K];
    for (int l = 0; l < K; ++l) {
        const Ray& r = rays[std::size_t(l) % rays.size()];
        v[0][l] = r.org.x, v[1][l] = r.org.y, v[2][l] = r.org.z;
        v[3][l] = r.dir.x, v[4][l] = r.dir.y, v[5][l] = r.dir.z;
    }
    RayK<K> p;
    p.org = {load<K>(v[0]), load<K>(v[1]), load<K>(v[2])};
    p.dir = {load<K>(v[3]), load<K>(v[4]), load<K>(v[5])};
    p.tmin = vfloat<K>(0.0f), p.tmax = vfloat<K>(kInf);
    return p;
}

/// Every lane of a packet span equals the scalar span of its ray, bit for bit where hit.
template <int K>
void check_lanes(const ShapeSpan<K>& packet, const std::vector<ShapeSpan<1>>& scalar) {
    alignas(64) float t0[K], t1[K], n[6][K];
    store(t0, packet.t0), store(t1, packet.t1);
    for (int k = 0; k < 3; ++k) store(n[k], packet.n0[k]), store(n[3 + k], packet.n1[k]);
    const int hits = movemask(packet.hit);
    for (int l = 0; l < K; ++l) {
        const ShapeSpan<1>& s = scalar[std::size_t(l) % scalar.size()];
        INFO("lane " << l);
        REQUIRE(bool(hits >> l & 1) == s.hit);
        if (!s.hit) continue;
        CHECK(t0[l] == s.t0);
        CHECK(t1[l] == s.t1);
        for (int k = 0; k < 3; ++k) CHECK(n[k][l] == s.n0[k]);
        for (int k = 0; k < 3; ++k) CHECK(n[3 + k][l] == s.n1[k]);
    }
}

bool finite_direction(const Vec3& n) {
    const Vec3 u = normalize_scaled(n);
    return std::isfinite(u.x) && std::isfinite(u.y) && std::isfinite(u.z);
}

} // namespace

TEMPLATE_LIST_TEST_CASE("a sphere seen from 1e30 away, or by rays of length 1e30 and 1e-30, is "
                        "hit with a finite normal, the packet as the scalar test",
                        "[geometry][extreme]", test::PacketWidths) {
    constexpr int K = TestType::value;
    // The first ray's |f|^2 overflows for the unit sphere (the NaN normals of the
    // sphere_1e30_around scene); the next two have |d|^2 overflowing and underflowing; the
    // last is ordinary, so a packet mixes rescaled and common lanes.
    const std::vector<Ray> rays = {{{6e29f, -6e29f, -6e29f}, {-0.5f, 0.5f, 0.5f}, 0.0f, kInf},
                                   {{0, 0, 5}, {0, 0, -1e30f}, 0.0f, kInf},
                                   {{0, 0, 5}, {0, 0, -1e-30f}, 0.0f, kInf},
                                   {{0.25f, 0, 5}, {0, 0, -1}, 0.0f, kInf}};
    std::vector<ShapeSpan<1>> scalar;
    for (const Ray& r : rays) scalar.push_back(intersect_sphere<1>(r, {0, 0, 0}, 1.0f));
    // From 1e30 the hit is below float's resolution, but it must be finite and face the ray.
    if (scalar[0].hit) {
        CHECK(std::isfinite(scalar[0].t0));
        CHECK(finite_direction(scalar[0].n0));
        CHECK(dot(scalar[0].n0, rays[0].dir) < 0.0f);
    }
    REQUIRE(scalar[1].hit);
    CHECK(scalar[1].t0 == 4e-30f);
    CHECK(normalize_scaled(scalar[1].n0).z == 1.0f);
    REQUIRE(scalar[2].hit);
    CHECK(scalar[2].t0 == Approx(4e30f));
    CHECK(normalize_scaled(scalar[2].n0).z == 1.0f);
    REQUIRE(scalar[3].hit);
    check_lanes<K>(intersect_sphere<K>(packet_of<K>(rays), {0, 0, 0}, 1.0f), scalar);
}

TEMPLATE_LIST_TEST_CASE("cylinders of radius 1e30 and 1e-30 are hit with finite normals, the "
                        "packet as the scalar test",
                        "[geometry][extreme]", test::PacketWidths) {
    constexpr int K = TestType::value;
    const std::vector<Ray> rays = {{{0, 0.5f, 5}, {0, 0, -1}, 0.0f, kInf},
                                   {{0, 0.5f, 5}, {0.6f, 0.1f, -0.8f}, 0.0f, kInf},
                                   {{0, 0, 5}, {0, -1, 0}, 0.0f, kInf},
                                   {{0, 0, 5}, {0, 0, -1}, 0.0f, kInf}};
    // The camera inside a cylinder 1e30 across and 1e30 high: r^2 overflows without the units.
    std::vector<ShapeSpan<1>> huge;
    for (const Ray& r : rays) huge.push_back(intersect_cylinder<1>(r, 1e30f, 1e30f));
    for (std::size_t i = 0; i < huge.size(); ++i) {
        INFO("ray " << i);
        REQUIRE(huge[i].hit);
        CHECK(huge[i].t1 > 1e29f);
        CHECK(std::isfinite(huge[i].t1));
        CHECK(finite_direction(huge[i].n1));
    }
    check_lanes<K>(intersect_cylinder<K>(packet_of<K>(rays), 1e30f, 1e30f), huge);
    // A thread 1e-30 thick, straight ahead of the last ray: r^2 underflows, the side normal
    // (the hit point's xz, 1e-30 against rounding noise of 5e-7) is taken from the foot of the
    // perpendicular instead.
    std::vector<ShapeSpan<1>> thin;
    for (const Ray& r : rays) thin.push_back(intersect_cylinder<1>(r, 1e-30f, 3.0f));
    REQUIRE(thin[3].hit);
    CHECK(thin[3].t0 == Approx(5.0f));
    CHECK(finite_direction(thin[3].n0));
    CHECK(dot(thin[3].n0, rays[3].dir) < 0.0f);
    check_lanes<K>(intersect_cylinder<K>(packet_of<K>(rays), 1e-30f, 3.0f), thin);
    // And an ordinary cylinder keeps its exact roots.
    CHECK(intersect_cylinder<1>(rays[3], 1.0f, 2.0f).t0 == 4.0f);
}

TEST_CASE("offset_ray_origin moves nothing along a NaN or infinite normal, without UB",
          "[math][offset][extreme]") {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (const Vec3& n : {Vec3{nan, nan, nan}, Vec3{kInf, 0, -kInf}}) {
        const Vec3 p{1.5f, -2.0f, 1e30f};
        const Vec3 q = offset_ray_origin<1>(p, n);
        CHECK(q.x == p.x);
        CHECK(q.y == p.y);
        CHECK(q.z == p.z);
    }
    const Vec3 q = offset_ray_origin<1>(Vec3{nan, kInf, 1}, Vec3{0, 0, 1});
    CHECK(q.z > 1.0f);
}
