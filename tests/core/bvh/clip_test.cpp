// core/bvh/clip.h: a clipped triangle's bounds hold every point of the triangle inside the box
// (sampled), lie inside the box and the triangle's bounds, are tight on known cases, and stay
// finite for huge coordinates and degenerate triangles.

#include <random>

#include "core/bvh/clip.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::bvh;

namespace {

AABB bounds_of(const Vec3& a, const Vec3& b, const Vec3& c) {
    AABB t = AABB::of_point(a);
    t.extend(b).extend(c);
    return t;
}

bool inside(const AABB& outer, const AABB& inner) {
    return outer.contains(inner.lo) && outer.contains(inner.hi);
}

/// Points of the triangle (barycentric samples, its corners and edge midpoints) inside `box`
/// must lie in `clipped`; returns how many were inside the box.
int check_samples(const Vec3& a, const Vec3& b, const Vec3& c, const AABB& box, const AABB& clipped,
                  std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    int in_box = 0;
    auto check = [&](float s, float t) {
        // In double: float would round points off the triangle, and overflow on huge edges.
        Vec3 p;
        for (int k = 0; k < 3; ++k)
            p[k] = float(double(a[k]) + (double(b[k]) - a[k]) * s + (double(c[k]) - a[k]) * t);
        if (!box.contains(p)) return;
        ++in_box;
        CHECK(clipped.contains(p));
    };
    check(0, 0), check(1, 0), check(0, 1), check(0.5f, 0), check(0, 0.5f), check(0.5f, 0.5f);
    for (int i = 0; i < 400; ++i) {
        float s = u(rng), t = u(rng);
        if (s + t > 1.0f) s = 1.0f - s, t = 1.0f - t;
        check(s, t);
    }
    return in_box;
}

} // namespace

TEST_CASE("a clipped triangle's bounds are those of the polygon left", "[bvh][clip]") {
    const Vec3 a{0, 0, 0}, b{4, 0, 0}, c{0, 4, 0};
    // Inside the box: the triangle's own bounds.
    const AABB all = clip_triangle(a, b, c, {{-1, -1, -1}, {5, 5, 1}});
    CHECK(all.lo.x == 0.0f);
    CHECK(all.hi.x == 4.0f);
    CHECK(all.hi.y == 4.0f);
    CHECK(all.lo.z == 0.0f);
    CHECK(all.hi.z == 0.0f);
    // The slab 1 <= x <= 2 holds 0 <= y <= 4 - x: y up to 3, not the box's 10.
    const AABB slab = clip_triangle(a, b, c, {{1, -1, -1}, {2, 10, 1}});
    CHECK(slab.lo.x == 1.0f);
    CHECK(slab.hi.x == 2.0f);
    CHECK(slab.lo.y == 0.0f);
    CHECK(slab.hi.y == Approx(3.0f).margin(1e-6));
    CHECK(slab.hi.y >= 3.0f);
    // A corner box the hypotenuse cuts: x, y in [2.5, 4] holds nothing of x + y <= 4.
    CHECK(clip_triangle(a, b, c, {{2.5f, 2.5f, -1}, {4, 4, 1}}).is_empty());
    // A box away from the plane z = 0.
    CHECK(clip_triangle(a, b, c, {{0, 0, 0.5f}, {4, 4, 1}}).is_empty());
}

TEST_CASE("clipped bounds hold the triangle's part and lie in the box", "[bvh][clip]") {
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int sampled = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
        const Vec3 p{u(rng), u(rng), u(rng)}, q{u(rng), u(rng), u(rng)};
        AABB box = AABB::of_point(p);
        box.extend(q);
        const AABB clipped = clip_triangle(a, b, c, box);
        if (!clipped.is_empty()) {
            CHECK(inside(box, clipped));
            CHECK(inside(bounds_of(a, b, c), clipped));
        }
        sampled += check_samples(a, b, c, box, clipped, rng);
    }
    CHECK(sampled > 10000);
}

TEST_CASE("the two sides of a split cover the triangle", "[bvh][clip]") {
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 2000; ++i) {
        const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
        const AABB box = bounds_of(a, b, c);
        const int axis = i % 3;
        const float pos = 0.5f * u(rng);
        AABB left_box = box, right_box = box;
        left_box.hi[axis] = std::min(box.hi[axis], pos);
        right_box.lo[axis] = std::max(box.lo[axis], pos);
        const AABB left = clip_triangle(a, b, c, left_box);
        const AABB right = clip_triangle(a, b, c, right_box);
        check_samples(a, b, c, left_box, left, rng);
        check_samples(a, b, c, right_box, right, rng);
        // The binning's estimate: each side within the box and on its side of the plane.
        AABB el, er;
        split_triangle(a, b, c, axis, pos, box, el, er);
        if (!el.is_empty()) CHECK(el.hi[axis] <= pos);
        if (!er.is_empty()) CHECK(er.lo[axis] >= pos);
        if (box.lo[axis] < pos && box.hi[axis] > pos) {
            CHECK_FALSE(el.is_empty());
            CHECK_FALSE(er.is_empty());
        }
    }
}

TEST_CASE("huge coordinates and degenerate triangles clip to finite, conservative bounds",
          "[bvh][clip]") {
    std::mt19937 rng(29);
    const float big = 3e38f;
    // Edges longer than FLT_MAX: in float, b - a would overflow to inf and the lerp to NaN.
    const Vec3 a{-big, -1, 0}, b{big, 1, 0}, c{0, big, 1};
    const AABB box{{-1, -1, -1}, {1, 1, 1}};
    const AABB clipped = clip_triangle(a, b, c, box);
    REQUIRE_FALSE(clipped.is_empty());
    CHECK(std::isfinite(clipped.lo.x + clipped.lo.y + clipped.lo.z + clipped.hi.x + clipped.hi.y +
                        clipped.hi.z));
    CHECK(inside(box, clipped));
    CHECK(check_samples(a, b, c, box, clipped, rng) > 0);
    // One huge vertex, the others near the box.
    const Vec3 far{1e30f, 0.25f, 0.5f};
    const AABB one = clip_triangle({0, 0, 0}, {0, 1, 0}, far, box);
    CHECK(inside(box, one));
    CHECK(one.hi.x == 1.0f);
    // Axis-aligned (flat in z) and collinear (zero area) triangles.
    const AABB flat = clip_triangle({-2, -2, 0.25f}, {2, -2, 0.25f}, {0, 2, 0.25f}, box);
    CHECK(flat.lo.z == 0.25f);
    CHECK(flat.hi.z == 0.25f);
    CHECK(flat.hi.y == 1.0f);
    const AABB line = clip_triangle({-2, -2, -2}, {0, 0, 0}, {2, 2, 2}, box);
    REQUIRE_FALSE(line.is_empty());
    CHECK(line.lo.x == -1.0f);
    CHECK(line.hi.z == 1.0f);
    const AABB point =
        clip_triangle({0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}, box);
    CHECK(point.lo.x == 0.5f);
    CHECK(point.hi.x == 0.5f);
}
