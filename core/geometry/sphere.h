#pragma once
// Ray/sphere: entry and exit of K rays through one sphere (K = 1 is the oracle).

#include "core/geometry/shape_span.h"
#include "core/math/quadratic.h"
#include "core/math/ray.h"
#include "core/math/vec3.h"

namespace pips {

/// |f|^2 and |d|^2 (in the units a sphere or cylinder test has chosen) that the tests trust not
/// to have overflowed or underflowed, nor to overflow in the products that follow: 2^64 and
/// 2^-64. Lanes outside are solved again, rescaled per ray (a rarely taken branch).
inline constexpr float kSquareHigh = 18446744073709551616.0f;
inline constexpr float kSquareLow = 1.0f / kSquareHigh;

namespace detail {

/// The sphere test proper, with f = org - centre, the direction d and the radius r already in
/// the units it is solved in; the roots come out in units of d's parameter. kFar: the normals
/// from the foot of the perpendicular, perp -+ d sqrt((r^2 - |perp|^2) / a), instead of f + d t,
/// which cancels to rounding noise (or to zero) when the sphere is tiny for its distance; where
/// even they vanish (r^2 underflowed) the normal faces the ray.
template <int K, bool kFar = false>
inline ShapeSpan<K> sphere_span(const Vec3v<K>& f, const Vec3v<K>& d, const vfloat<K>& r,
                                vfloat<K>& a, vfloat<K>& ff) {
    using F = vfloat<K>;
    a = dot(d, d);
    const F fd = dot(f, d);
    const Vec3v<K> perp = f - d * (fd / a);
    const F r2 = r * r;
    const F discriminant = F(4.0f) * a * (r2 - dot(perp, perp));
    ff = dot(f, f);
    const F c = ff - r2;
    const QuadraticRoots<K> roots = solve_quadratic<K>(a, F(2.0f) * fd, c, discriminant);
    ShapeSpan<K> s;
    s.hit = roots.real & (a > F(0.0f));
    s.t0 = roots.t0;
    s.t1 = roots.t1;
    // Normals in the scaled units: only their direction is wanted.
    if constexpr (kFar) {
        const F zero(0.0f);
        const Vec3v<K> along = d * sqrt(max(r2 - dot(perp, perp), zero) / a);
        s.n0 = perp - along;
        s.n1 = perp + along;
        const vbool<K> none = (s.n0.x == zero) & (s.n0.y == zero) & (s.n0.z == zero);
        s.n0 = select(none, -d, s.n0);
        s.n1 = select(none, d, s.n1);
    } else {
        s.n0 = f + d * roots.t0;
        s.n1 = f + d * roots.t1;
    }
    return s;
}

} // namespace detail

/// Both crossings of the ray's line with the sphere. The discriminant is formed from the part of
/// f = org - centre perpendicular to the ray, 4 a (r^2 - |f - (f.d / a) d|^2), which keeps its
/// precision when the sphere is small and far away (Haines et al., "Precision Improvements for
/// Ray/Sphere Intersection", Ray Tracing Gems ch. 7). A tangent ray touches in one point
/// (t0 = t1). Normals point along p - centre at each crossing (their length is arbitrary).
template <int K>
inline ShapeSpan<K> intersect_sphere(const RayK<K>& ray, const Vec3& centre, float radius) {
    using F = vfloat<K>;
    // Solved in units of a power of two near the radius (t scaled back): the same numbers bit
    // for bit for ordinary spheres, and no overflow of r^2 for a radius of 1e30, nor underflow
    // for one of 1e-30.
    float unit, inv;
    power_of_two_below(radius, unit, inv);
    const Vec3v<K> f0 = ray.org - Vec3v<K>(centre);
    F a, ff;
    ShapeSpan<K> s = detail::sphere_span<K>(f0 * F(inv), ray.dir, F(radius * inv), a, ff);
    s.t0 = s.t0 * F(unit);
    s.t1 = s.t1 * F(unit);
    // Rays far from the sphere for its size (a small sphere seen from 1e30 away: |f|^2
    // overflows) or whose directions are huge or tiny (shadow rays to a light 1e30 or 1e-30
    // away: |d|^2 overflows or underflows) are solved again with f and r in units of a power of
    // two near max(r, |f|) and d in units of one near |d|, one per ray: exact scalings, so t
    // only changes where the first solution had overflowed or underflowed. The common path pays
    // three compares and the branch.
    const vbool<K> trusted = (ff <= F(kSquareHigh)) & (a <= F(kSquareHigh)) & (a >= F(kSquareLow));
    // all() rather than any(!trusted): a mask's negation costs several instructions on AVX2.
    if (!all(trusted)) {
        const vbool<K> rescale = !trusted;
        const F rad(radius);
        F f_unit, f_inv, d_unit, d_inv;
        power_of_two_units<K>(max(rad, max(abs(f0.x), max(abs(f0.y), abs(f0.z)))), f_unit, f_inv);
        power_of_two_units<K>(max(abs(ray.dir.x), max(abs(ray.dir.y), abs(ray.dir.z))), d_unit,
                              d_inv);
        F a2, ff2;
        const ShapeSpan<K> r =
            detail::sphere_span<K, true>(f0 * f_inv, ray.dir * d_inv, rad * f_inv, a2, ff2);
        s.hit = select(rescale, r.hit, s.hit);
        s.t0 = select(rescale, r.t0 * f_unit * d_inv, s.t0);
        s.t1 = select(rescale, r.t1 * f_unit * d_inv, s.t1);
        s.n0 = select(rescale, r.n0, s.n0);
        s.n1 = select(rescale, r.n1, s.n1);
    }
    return s;
}

} // namespace pips
