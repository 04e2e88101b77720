#pragma once
// The watertight ray/triangle test, one triangle against K rays (K = 1 is the oracle).

#include <cmath>

#include "core/math/ray.h"
#include "simd/simd.h"

namespace pips {

/// Per-ray constants of the watertight test: the axis the ray runs along most (kz), the two
/// others (kx, ky, swapped when the ray runs down kz so the winding is kept) and the shear that
/// maps the ray onto +z. Computed once per ray (packet), reused for every triangle.
template <int K>
struct TriangleRay {
    Vec3v<K> org;
    vint<K> kx, ky, kz;
    vfloat<K> sx, sy, sz;
    vfloat<K> tmin, tmax;

    explicit TriangleRay(const RayK<K>& ray) : org(ray.org), tmin(ray.tmin), tmax(ray.tmax) {
        const Vec3v<K> a = abs(ray.dir);
        const vbool<K> x_max = (a.x >= a.y) & (a.x >= a.z);
        const vbool<K> y_max = (a.y > a.x) & (a.y >= a.z); // and so not x_max
        kz = select(x_max, vint<K>(0), select(y_max, vint<K>(1), vint<K>(2)));
        vint<K> x = select(x_max, vint<K>(1), select(y_max, vint<K>(2), vint<K>(0)));
        vint<K> y = select(x_max, vint<K>(2), select(y_max, vint<K>(0), vint<K>(1)));
        const vbool<K> down = component(ray.dir, kz) < vfloat<K>(0.0f);
        kx = select(down, y, x);
        ky = select(down, x, y);
        const vfloat<K> dz = component(ray.dir, kz);
        sx = component(ray.dir, kx) / dz;
        sy = component(ray.dir, ky) / dz;
        sz = vfloat<K>(1.0f) / dz;
    }

    /// v[k] per lane, k in {0, 1, 2}.
    static vfloat<K> component(const Vec3v<K>& v, const vint<K>& k) {
        if constexpr (K == 1) {
            return v[k];
        } else {
            const auto k0 = xsimd::bool_cast(k == vint<K>(0));
            const auto k1 = xsimd::bool_cast(k == vint<K>(1));
            return select(k0, v.x, select(k1, v.y, v.z));
        }
    }
};

template <int K>
struct TriangleHit {
    vbool<K> hit;
    vfloat<K> t, u, v; ///< distance and barycentrics of v1 (u) and v2 (v)
};

/// Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection", JCGT 2(1) 2013: in the ray's
/// sheared space the edge functions U, V, W decide inside/outside with consistent rounding on
/// shared edges, so no ray slips through a mesh between two triangles; where an edge function
/// rounds to exactly 0 it is recomputed in double, as the paper prescribes. Both faces hit.
template <int K>
inline TriangleHit<K> intersect_triangle(const TriangleRay<K>& r, const vbool<K>& active,
                                         const Vec3& v0, const Vec3& v1, const Vec3& v2) {
    using F = vfloat<K>;
    const Vec3v<K> a = Vec3v<K>(v0) - r.org;
    const Vec3v<K> b = Vec3v<K>(v1) - r.org;
    const Vec3v<K> c = Vec3v<K>(v2) - r.org;
    auto comp = [&](const Vec3v<K>& p, const vint<K>& k) {
        return TriangleRay<K>::component(p, k);
    };
    const F az = comp(a, r.kz), bz = comp(b, r.kz), cz = comp(c, r.kz);
    const F ax = fma(-r.sx, az, comp(a, r.kx)), ay = fma(-r.sy, az, comp(a, r.ky));
    const F bx = fma(-r.sx, bz, comp(b, r.kx)), by = fma(-r.sy, bz, comp(b, r.ky));
    const F cx = fma(-r.sx, cz, comp(c, r.kx)), cy = fma(-r.sy, cz, comp(c, r.ky));
    F u = cx * by - cy * bx;
    F v = ax * cy - ay * cx;
    F w = bx * ay - by * ax;

    const F zero(0.0f);
    const vbool<K> on_edge = (u == zero) | (v == zero) | (w == zero);
    if (any(on_edge & active)) {
        alignas(64) float lu[K], lv[K], lw[K];
        alignas(64) float lax[K], lay[K], lbx[K], lby[K], lcx[K], lcy[K];
        store(lu, u), store(lv, v), store(lw, w);
        store(lax, ax), store(lay, ay), store(lbx, bx), store(lby, by), store(lcx, cx),
            store(lcy, cy);
        for (int l = 0; l < K; ++l) {
            lu[l] = float(double(lcx[l]) * lby[l] - double(lcy[l]) * lbx[l]);
            lv[l] = float(double(lax[l]) * lcy[l] - double(lay[l]) * lcx[l]);
            lw[l] = float(double(lbx[l]) * lay[l] - double(lby[l]) * lax[l]);
        }
        u = load<K>(lu), v = load<K>(lv), w = load<K>(lw);
    }

    const vbool<K> some_negative = (u < zero) | (v < zero) | (w < zero);
    const vbool<K> some_positive = (u > zero) | (v > zero) | (w > zero);
    const F det = u + v + w;
    const F t_scaled = fma(u, r.sz * az, fma(v, r.sz * bz, w * (r.sz * cz)));
    // Compare t against the interval without dividing: t = t_scaled / det, det of either sign.
    const F sign = copysign(F(1.0f), det);
    const F ts = t_scaled * sign, adet = abs(det);
    const vbool<K> hit = active & !(some_negative & some_positive) & (det != zero) &
                         (ts > r.tmin * adet) & (ts <= r.tmax * adet);
    const F inv_det = F(1.0f) / det;
    return {hit, t_scaled * inv_det, v * inv_det, w * inv_det};
}

} // namespace pips
