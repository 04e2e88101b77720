#pragma once
// AABB: axis-aligned bounds, empty by default, with the operations BVH builds use.

#include <cmath>

#include "core/math/affine.h"

namespace pips {

struct AABB {
    Vec3 lo{kInf, kInf, kInf};
    Vec3 hi{-kInf, -kInf, -kInf};

    static AABB empty() { return {}; }
    static AABB of_point(const Vec3& p) { return {p, p}; }

    /// True when lo > hi on some axis (the default-constructed box), or when a bound is NaN.
    bool is_empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }

    /// Grows to hold q. fmin/fmax skip NaN, so a NaN point never poisons the bounds.
    AABB& extend(const Vec3& q) {
        lo = {std::fmin(lo.x, q.x), std::fmin(lo.y, q.y), std::fmin(lo.z, q.z)};
        hi = {std::fmax(hi.x, q.x), std::fmax(hi.y, q.y), std::fmax(hi.z, q.z)};
        return *this;
    }
    AABB& extend(const AABB& b) {
        lo = {std::fmin(lo.x, b.lo.x), std::fmin(lo.y, b.lo.y), std::fmin(lo.z, b.lo.z)};
        hi = {std::fmax(hi.x, b.hi.x), std::fmax(hi.y, b.hi.y), std::fmax(hi.z, b.hi.z)};
        return *this;
    }
    /// The overlap; empty when the boxes are disjoint.
    AABB intersect(const AABB& b) const {
        return {{std::fmax(lo.x, b.lo.x), std::fmax(lo.y, b.lo.y), std::fmax(lo.z, b.lo.z)},
                {std::fmin(hi.x, b.hi.x), std::fmin(hi.y, b.hi.y), std::fmin(hi.z, b.hi.z)}};
    }
    bool contains(const Vec3& q) const {
        return q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y && q.z >= lo.z &&
               q.z <= hi.z;
    }

    Vec3 diagonal() const { return hi - lo; }
    Vec3 centroid() const { return (lo + hi) * 0.5f; }
    /// Half the surface area: what the SAH compares (0 for an empty box).
    float half_area() const {
        if (is_empty()) return 0.0f;
        const Vec3 d = diagonal();
        return d.x * d.y + d.y * d.z + d.z * d.x;
    }
    int largest_axis() const { return max_dimension(diagonal()); }
};

/// Bounds of a transformed box, from the transformed centre and the absolute linear part
/// (Arvo, "Transforming Axis-Aligned Bounding Boxes", Graphics Gems 1990). Exact for the box's
/// corners up to rounding; rounded outward by a few ulp so it stays conservative.
inline AABB transform_bounds(const Affine& m, const AABB& b) {
    if (b.is_empty()) return b;
    const Vec3 c = m.point(b.centroid());
    const Vec3 e = b.diagonal() * 0.5f;
    const Vec3 r = abs(m.cx) * e.x + abs(m.cy) * e.y + abs(m.cz) * e.z;
    // Relative slack covers the rounding of the centre and extent computations (a few ulp each).
    const Vec3 slack = (abs(c) + r) * 4e-7f;
    return {c - r - slack, c + r + slack};
}

} // namespace pips
