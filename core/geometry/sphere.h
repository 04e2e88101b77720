#pragma once
// Ray/sphere: entry and exit distances of K rays through one sphere (K = 1 is the oracle).

#include "core/math/quadratic.h"
#include "core/math/ray.h"

namespace pips {

template <int K>
struct SphereSpan {
    vbool<K> hit; ///< the line of the ray meets the sphere
    vfloat<K> t0; ///< entry distance (may lie before the ray's tmin)
    vfloat<K> t1; ///< exit distance
};

/// Both crossings of the ray's line with the sphere, so that callers can take the first one in
/// [tmin, tmax] (closest hit) or the whole span (CSG). The discriminant is formed from the part
/// of f = org - centre perpendicular to the ray, 4 a (r^2 - |f - (f.d / a) d|^2), which keeps its
/// precision when the sphere is small and far away (Haines et al., "Precision Improvements for
/// Ray/Sphere Intersection", Ray Tracing Gems ch. 7).
template <int K>
inline SphereSpan<K> intersect_sphere(const RayK<K>& ray, const Vec3& centre, float radius) {
    using F = vfloat<K>;
    const Vec3v<K> f = ray.org - Vec3v<K>(centre);
    const F a = dot(ray.dir, ray.dir);
    const F fd = dot(f, ray.dir);
    const Vec3v<K> perp = f - ray.dir * (fd / a);
    const F r2(radius * radius);
    const F discriminant = F(4.0f) * a * (r2 - dot(perp, perp));
    const F c = dot(f, f) - r2;
    const QuadraticRoots<K> roots = solve_quadratic<K>(a, F(2.0f) * fd, c, discriminant);
    return {roots.real, roots.t0, roots.t1};
}

} // namespace pips
