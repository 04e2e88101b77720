#pragma once
// Ray/cylinder: Inventor's SoCylinder (radius r, height h along y, centred on the origin, side and
// both caps) as a solid, for K rays in its object space (K = 1 is the oracle).

#include "core/geometry/shape_span.h"
#include "core/math/quadratic.h"
#include "core/math/ray.h"

namespace pips {

/// The solid is the infinite cylinder x^2 + z^2 <= r^2 intersected with the slab |y| <= h / 2, so
/// the span is the overlap of the two intervals and each end takes the normal of the surface that
/// bounds it (side (x, 0, z) or cap (0, +-1, 0)). The side's discriminant uses the perpendicular
/// form of the sphere (Haines et al., Ray Tracing Gems ch. 7) in the xz plane. A ray parallel to
/// the axis meets the side nowhere: it is inside for all t when within the radius. A ray parallel
/// to the caps (dy = 0) is inside the slab for all t when |y| <= h / 2. Boundaries count as inside.
template <int K>
inline ShapeSpan<K> intersect_cylinder(const RayK<K>& ray, float radius, float height) {
    using F = vfloat<K>;
    const F zero(0.0f), inf(kInf);
    const F ox = ray.org.x, oz = ray.org.z, dx = ray.dir.x, dz = ray.dir.z;
    // Side: a t^2 + b t + c with a = dx^2 + dz^2.
    const F a = fma(dx, dx, dz * dz);
    const F od = fma(ox, dx, oz * dz);
    const F r2(radius * radius);
    const F px = ox - dx * (od / a), pz = oz - dz * (od / a);
    const F disc = F(4.0f) * a * (r2 - fma(px, px, pz * pz));
    const F c = fma(ox, ox, oz * oz) - r2;
    const QuadraticRoots<K> side = solve_quadratic<K>(a, F(2.0f) * od, c, disc);
    const vbool<K> parallel = a == zero;
    const vbool<K> within = c <= zero;
    const F s0 = select(parallel, select(within, -inf, inf), side.t0);
    const F s1 = select(parallel, select(within, inf, -inf), side.t1);
    const vbool<K> side_ok = parallel | side.real;
    // Caps: the slab |y| <= h / 2.
    const F half(0.5f * height);
    const F inv_dy = F(1.0f) / ray.dir.y;
    const F ya = (-half - ray.org.y) * inv_dy, yb = (half - ray.org.y) * inv_dy;
    const vbool<K> flat = ray.dir.y == zero;
    const vbool<K> in_slab = abs(ray.org.y) <= half;
    const F c0 = select(flat, select(in_slab, -inf, inf), min(ya, yb));
    const F c1 = select(flat, select(in_slab, inf, -inf), max(ya, yb));
    // Overlap, and which surface bounds each end.
    const vbool<K> cap_entry = c0 > s0;
    const vbool<K> cap_exit = c1 < s1;
    ShapeSpan<K> s;
    s.t0 = select(cap_entry, c0, s0);
    s.t1 = select(cap_exit, c1, s1);
    // A bounded solid gives a finite span to every line; a zero direction gives none.
    s.hit = side_ok & (s.t0 <= s.t1) & (s.t0 > -inf) & (s.t1 < inf);
    const F cap_sign_entry = select(ray.dir.y > zero, F(-1.0f), F(1.0f));
    const Vec3v<K> p0 = ray.org + ray.dir * s.t0, p1 = ray.org + ray.dir * s.t1;
    s.n0 = select(cap_entry, Vec3v<K>{zero, cap_sign_entry, zero}, Vec3v<K>{p0.x, zero, p0.z});
    s.n1 = select(cap_exit, Vec3v<K>{zero, -cap_sign_entry, zero}, Vec3v<K>{p1.x, zero, p1.z});
    return s;
}

} // namespace pips
