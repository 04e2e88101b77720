#pragma once
// Ray/box: Inventor's SoCube (width, height, depth centred on the origin) as a solid, for K rays in
// its object space (K = 1 is the oracle).

#include "core/geometry/shape_span.h"
#include "core/math/ray.h"

namespace pips {

/// The slab test over the three axes. Each end takes the normal of the face that bounds it. A
/// ray parallel to a pair of faces is inside that slab for all t when between them and outside
/// otherwise; a ray lying exactly in a face plane makes 0 * inf = NaN there, and the NaN rule of
/// pips::min/max (the second operand wins) ignores that slab: boundaries count as inside.
template <int K>
inline ShapeSpan<K> intersect_box(const RayK<K>& ray, const Vec3& half_size) {
    using F = vfloat<K>;
    const F zero(0.0f), inf(kInf);
    F t0(-kInf), t1(kInf);
    vint<K> axis0(0), axis1(0);
    vbool<K> outside_parallel = t0 > t1; // all false
    for (int k = 0; k < 3; ++k) {
        const F h(half_size[k]);
        const F inv = F(1.0f) / ray.dir[k];
        const F ta = (-h - ray.org[k]) * inv, tb = (h - ray.org[k]) * inv;
        const F near = min(ta, tb), far = max(ta, tb);
        const vbool<K> parallel = ray.dir[k] == zero;
        outside_parallel = outside_parallel | (parallel & (abs(ray.org[k]) > h));
        const vbool<K> new_near = near > t0, new_far = far < t1;
        t0 = select(new_near, near, t0);
        t1 = select(new_far, far, t1);
        axis0 = select(new_near, vint<K>(k), axis0);
        axis1 = select(new_far, vint<K>(k), axis1);
    }
    ShapeSpan<K> s;
    // A bounded solid gives a finite span to every line; a zero direction gives none.
    s.hit = (!outside_parallel) & (t0 <= t1) & (t0 > -inf) & (t1 < inf);
    s.t0 = t0;
    s.t1 = t1;
    // Entry face faces against the ray on its axis, exit face along it.
    for (int k = 0; k < 3; ++k) {
        const vbool<K> on0 = float_mask(axis0 == vint<K>(k));
        const vbool<K> on1 = float_mask(axis1 == vint<K>(k));
        const F along = select(ray.dir[k] > zero, F(1.0f), F(-1.0f));
        s.n0[k] = select(on0, -along, zero);
        s.n1[k] = select(on1, along, zero);
    }
    return s;
}

} // namespace pips
