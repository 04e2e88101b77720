#pragma once
// Ray/sphere: entry and exit of K rays through one sphere (K = 1 is the oracle).

#include "core/geometry/shape_span.h"
#include "core/math/quadratic.h"
#include "core/math/ray.h"
#include "core/math/vec3.h"

namespace pips {

/// Both crossings of the ray's line with the sphere. The discriminant is formed from the part of
/// f = org - centre perpendicular to the ray, 4 a (r^2 - |f - (f.d / a) d|^2), which keeps its
/// precision when the sphere is small and far away (Haines et al., "Precision Improvements for
/// Ray/Sphere Intersection", Ray Tracing Gems ch. 7). A tangent ray touches in one point
/// (t0 = t1). Normals point along p - centre at each crossing.
template <int K>
inline ShapeSpan<K> intersect_sphere(const RayK<K>& ray, const Vec3& centre, float radius) {
    using F = vfloat<K>;
    // Solved in units of a power of two near the radius (t scaled back): the
    // same numbers bit for bit for ordinary spheres, and no overflow of r^2 and |f|^2 for a
    // radius of 1e30, nor underflow for one of 1e-30.
    const float unit = power_of_two_below(radius);
    const F inv(1.0f / unit), back(unit);
    const Vec3v<K> f = (ray.org - Vec3v<K>(centre)) * inv;
    const float r = radius / unit;
    const F a = dot(ray.dir, ray.dir);
    const F fd = dot(f, ray.dir);
    const Vec3v<K> perp = f - ray.dir * (fd / a);
    const F r2(r * r);
    const F discriminant = F(4.0f) * a * (r2 - dot(perp, perp));
    const F c = dot(f, f) - r2;
    const QuadraticRoots<K> roots = solve_quadratic<K>(a, F(2.0f) * fd, c, discriminant);
    ShapeSpan<K> s;
    s.hit = roots.real & (a > F(0.0f));
    s.t0 = roots.t0 * back;
    s.t1 = roots.t1 * back;
    // Normals in the scaled units: their length is about the scaled radius, not the radius
    // (callers want only their direction).
    s.n0 = f + ray.dir * roots.t0;
    s.n1 = f + ray.dir * roots.t1;
    return s;
}

} // namespace pips
