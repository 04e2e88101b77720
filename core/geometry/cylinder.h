#pragma once
// Ray/cylinder: Inventor's SoCylinder (radius r, height h along y, centred on the origin, side and
// both caps) as a solid, for K rays in its object space (K = 1 is the oracle).

#include "core/geometry/shape_span.h"
#include "core/geometry/sphere.h"
#include "core/math/quadratic.h"
#include "core/math/ray.h"
#include "core/math/vec3.h"

namespace pips {

namespace detail {

/// The side's quadratic a t^2 + b t + c in the xz plane, with (ox, oz), (dx, dz) and r already in
/// the units it is solved in; the roots come out in units of d's parameter.
template <int K>
inline QuadraticRoots<K> cylinder_side(const vfloat<K>& ox, const vfloat<K>& oz,
                                       const vfloat<K>& dx, const vfloat<K>& dz, const vfloat<K>& r,
                                       vfloat<K>& a, vfloat<K>& oo, vfloat<K>& c,
                                       vfloat<K>* far_normals = nullptr) {
    using F = vfloat<K>;
    a = fma(dx, dx, dz * dz);
    const F od = fma(ox, dx, oz * dz);
    const F r2 = r * r;
    const F px = ox - dx * (od / a), pz = oz - dz * (od / a);
    const F disc = F(4.0f) * a * (r2 - fma(px, px, pz * pz));
    oo = fma(ox, ox, oz * oz);
    c = oo - r2;
    if (far_normals) {
        // As the sphere's far normals (core/geometry/sphere.h): the xz parts of the side's
        // normals at entry and exit from the foot of the perpendicular, facing the ray where
        // they vanish.
        const F zero(0.0f);
        const F h = sqrt(max(r2 - fma(px, px, pz * pz), zero) / a);
        F* n = far_normals;
        n[0] = px - dx * h, n[1] = pz - dz * h, n[2] = px + dx * h, n[3] = pz + dz * h;
        const vbool<K> none = (n[0] == zero) & (n[1] == zero);
        n[0] = select(none, -dx, n[0]), n[1] = select(none, -dz, n[1]);
        n[2] = select(none, dx, n[2]), n[3] = select(none, dz, n[3]);
    }
    return solve_quadratic<K>(a, F(2.0f) * od, c, disc);
}

} // namespace detail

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
    // Side: a t^2 + b t + c with a = dx^2 + dz^2, solved as the sphere is (core/geometry/
    // sphere.h): in units of a power of two near the radius, which changes no bit for ordinary
    // cylinders and keeps r^2 finite and nonzero for radii of 1e30 and 1e-30; then again, for
    // the lanes whose |o|^2 or |d|^2 left the range they are trusted in, in units near
    // max(r, |o|) and near |d| per ray. Rays along the axis (a = 0) take that branch too: the
    // rescaled test gives them the same answer. Three compares and the branch on the common path.
    float unit, inv;
    power_of_two_below(radius, unit, inv);
    F a, oo, c;
    QuadraticRoots<K> side =
        detail::cylinder_side<K>(ox * F(inv), oz * F(inv), dx, dz, F(radius * inv), a, oo, c);
    side.t0 = side.t0 * F(unit);
    side.t1 = side.t1 * F(unit);
    const vbool<K> trusted = (oo <= F(kSquareHigh)) & (a <= F(kSquareHigh)) & (a >= F(kSquareLow));
    F far_normals[4];
    // all() rather than any(!trusted): a mask's negation costs several instructions on AVX2.
    const bool far = !all(trusted);
    vbool<K> rescale = trusted; // read only where far
    if (far) {
        rescale = !trusted;
        const F rad(radius);
        F o_unit, o_inv, d_unit, d_inv;
        power_of_two_units<K>(max(rad, max(abs(ox), abs(oz))), o_unit, o_inv);
        power_of_two_units<K>(max(abs(dx), abs(dz)), d_unit, d_inv);
        F a2, oo2, c2;
        const QuadraticRoots<K> r = detail::cylinder_side<K>(
            ox * o_inv, oz * o_inv, dx * d_inv, dz * d_inv, rad * o_inv, a2, oo2, c2, far_normals);
        side.real = select(rescale, r.real, side.real);
        side.t0 = select(rescale, r.t0 * o_unit * d_inv, side.t0);
        side.t1 = select(rescale, r.t1 * o_unit * d_inv, side.t1);
        a = select(rescale, a2, a);
        c = select(rescale, c2, c);
    }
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
    Vec3v<K> side0{p0.x, zero, p0.z}, side1{p1.x, zero, p1.z};
    if (far) {
        side0 = select(rescale, Vec3v<K>{far_normals[0], zero, far_normals[1]}, side0);
        side1 = select(rescale, Vec3v<K>{far_normals[2], zero, far_normals[3]}, side1);
    }
    s.n0 = select(cap_entry, Vec3v<K>{zero, cap_sign_entry, zero}, side0);
    s.n1 = select(cap_exit, Vec3v<K>{zero, -cap_sign_entry, zero}, side1);
    return s;
}

} // namespace pips
