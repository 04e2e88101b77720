// core/math/aabb.h: empty boxes, growth, overlap, area, and conservative transformed bounds.

#include <cmath>
#include <limits>
#include <random>

#include "core/math/aabb.h"

#include "catch2/catch.hpp"

using namespace pips;

TEST_CASE("an AABB starts empty and grows to hold what it is given", "[math][aabb]") {
    AABB b;
    CHECK(b.is_empty());
    CHECK(b.half_area() == 0.0f);
    b.extend(Vec3{1, 2, 3});
    CHECK_FALSE(b.is_empty());
    CHECK(b.half_area() == 0.0f);
    b.extend(Vec3{2, 4, 6});
    CHECK(b.half_area() == 1 * 2 + 2 * 3 + 3 * 1);
    CHECK(b.largest_axis() == 2);
    CHECK(b.contains({1.5f, 3, 4}));
    CHECK_FALSE(b.contains({0, 3, 4}));
    CHECK(b.centroid().y == 3.0f);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    b.extend(Vec3{nan, nan, nan});
    CHECK(b.lo.x == 1.0f);
    CHECK(b.hi.z == 6.0f);
    AABB c = AABB::of_point({10, 10, 10});
    c.extend(b);
    CHECK(c.lo.x == 1.0f);
    CHECK(c.hi.x == 10.0f);
}

TEST_CASE("intersect gives the overlap, empty when disjoint", "[math][aabb]") {
    const AABB a{{0, 0, 0}, {2, 2, 2}}, b{{1, 1, 1}, {3, 3, 3}}, far{{5, 5, 5}, {6, 6, 6}};
    const AABB o = a.intersect(b);
    CHECK(o.lo.x == 1.0f);
    CHECK(o.hi.x == 2.0f);
    CHECK(a.intersect(far).is_empty());
    CHECK(a.intersect(AABB::empty()).is_empty());
}

TEST_CASE("transform_bounds holds every transformed corner and stays tight", "[math][aabb]") {
    std::mt19937 rng(51);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 300; ++i) {
        const float mag = std::pow(10.0f, 7.0f * (u(rng) + 1.0f) / 2.0f - 1.0f);
        const Affine m = Affine::translate({u(rng) * mag, u(rng) * mag, u(rng) * mag}) *
                         Affine::rotate({u(rng), u(rng), u(rng) + 2.0f}, u(rng) * 3.0f) *
                         Affine::scale({1.0f + u(rng) * 0.9f, 2.0f, 0.5f});
        const AABB box{{u(rng), u(rng), u(rng)}, {1.5f, 1.5f, 1.5f}};
        const AABB t = transform_bounds(m, box);
        AABB corners;
        for (int c = 0; c < 8; ++c) {
            const Vec3 q{c & 1 ? box.hi.x : box.lo.x, c & 2 ? box.hi.y : box.lo.y,
                         c & 4 ? box.hi.z : box.lo.z};
            const Vec3 w = m.point(q);
            INFO("magnitude " << mag << " corner " << c);
            CHECK(t.contains(w));
            corners.extend(w);
        }
        // Arvo's bounds are the corners' bounds: only the slack separates them.
        CHECK(t.half_area() <= corners.half_area() * 1.001f + 1e-6f * mag * mag);
    }
    CHECK(transform_bounds(Affine::identity(), AABB::empty()).is_empty());
}
