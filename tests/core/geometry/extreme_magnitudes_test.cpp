// Issue 17: geometry of huge and tiny magnitudes (core/math/vec3.h normalize_scaled and
// cross_direction, core/geometry/sphere.h, core/geometry/triangle.h): finite answers where the
// plain formulas overflow or underflow, and bit-identical ones where they do not.

#include <cmath>

#include "core/geometry/shapes.h"
#include "core/geometry/sphere.h"
#include "core/geometry/triangle.h"
#include "core/math/vec3.h"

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
