#pragma once
// Möller and Trumbore, "Fast, Minimum Storage Ray/Triangle Intersection", JGT 2(1) 1997: the
// classic test, one ray against K triangles, here only as the comparison for the watertight test
// pips uses (bench/robustness_bench.cpp). Its edge tests are computed per triangle from different
// edge vectors, so two triangles sharing an edge can both reject a ray that crosses it.

#include "core/geometry/triangle.h"

namespace pips::bench {

template <int K>
inline TriangleHit<K> moller_trumbore(const Ray& ray, const vbool<K>& active, const Vec3v<K>& v0,
                                      const Vec3v<K>& v1, const Vec3v<K>& v2) {
    using F = vfloat<K>;
    const Vec3v<K> d(ray.dir), o(ray.org);
    const Vec3v<K> e1 = v1 - v0, e2 = v2 - v0;
    const Vec3v<K> p = cross(d, e2);
    const F det = dot(e1, p);
    const F inv = F(1.0f) / det;
    const Vec3v<K> s = o - v0;
    const F u = dot(s, p) * inv;
    const Vec3v<K> q = cross(s, e1);
    const F v = dot(d, q) * inv;
    const F t = dot(e2, q) * inv;
    const F zero(0.0f), one(1.0f);
    const vbool<K> hit = active & (abs(det) > zero) & (u >= zero) & (v >= zero) & (u + v <= one) &
                         (t > F(ray.tmin)) & (t <= F(ray.tmax));
    return {hit, t, u, v};
}

} // namespace pips::bench
