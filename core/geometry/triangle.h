#pragma once
// The watertight ray/triangle test, one triangle against K rays (K = 1 is the oracle).

#include <bit>
#include <cmath>
#include <cstdint>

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
    /// When every active lane shares one permutation (coherent packets nearly always do), its
    /// axes as scalars, so vertex components are picked once per triangle instead of per lane;
    /// uniform_kz < 0 otherwise. Set by use_uniform_permutation.
    int uniform_kx = -1, uniform_ky = -1, uniform_kz = -1;
    /// The origin permuted to (uniform_kx, uniform_ky, uniform_kz), when uniform_kz >= 0.
    Vec3v<K> uniform_org;
    /// Whether the active lanes also share their origin (camera rays do): the vertices'
    /// offsets from it are then computed once, in scalar, and broadcast; the same numbers.
    bool shared_origin = false;
    Vec3 shared_org{0, 0, 0}; ///< that origin, permuted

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

    TriangleRay() = default; ///< unset: lane_of fills one in

    /// Lane l of a packet's constants, for one ray (K = 1) tested on its own: the same numbers
    /// the packet's lane holds, so its hits are the packet lane's and the single-ray kernel's.
    template <int P>
    static TriangleRay lane_of(const TriangleRay<P>& r, int l) {
        static_assert(K == 1);
        TriangleRay one;
        one.org = lane(r.org, l);
        one.kx = lane(r.kx, l), one.ky = lane(r.ky, l), one.kz = lane(r.kz, l);
        one.sx = lane(r.sx, l), one.sy = lane(r.sy, l), one.sz = lane(r.sz, l);
        one.tmin = lane(r.tmin, l), one.tmax = lane(r.tmax, l);
        return one;
    }

    /// Looks for one permutation shared by the active lanes (see uniform_kz).
    void use_uniform_permutation(const vbool<K>& active) {
        uniform_kx = uniform_ky = uniform_kz = -1;
        shared_origin = false;
        std::uint32_t bits = movemask(active);
        if (!bits) return;
        const int first = std::countr_zero(bits);
        const int x = lane(kx, first), y = lane(ky, first), z = lane(kz, first);
        const vbool<K> same =
            float_mask((kx == vint<K>(x)) & (ky == vint<K>(y)) & (kz == vint<K>(z)));
        if ((movemask(same) & bits) != bits) return;
        uniform_kx = x, uniform_ky = y, uniform_kz = z;
        uniform_org = {org[x], org[y], org[z]};
        shared_org = lane(uniform_org, first);
        const vbool<K> same_org = (uniform_org.x == vfloat<K>(shared_org.x)) &
                                  (uniform_org.y == vfloat<K>(shared_org.y)) &
                                  (uniform_org.z == vfloat<K>(shared_org.z));
        shared_origin = (movemask(same_org) & bits) == bits;
    }

    /// v[k] per lane, k in {0, 1, 2}.
    static vfloat<K> component(const Vec3v<K>& v, const vint<K>& k) {
        if constexpr (K == 1) {
            return v[k];
        } else {
            const auto k0 = float_mask(k == vint<K>(0));
            const auto k1 = float_mask(k == vint<K>(1));
            return select(k0, v.x, select(k1, v.y, v.z));
        }
    }
};

/// The largest edge function the float test trusts: 2^64, so that t_scaled (an edge function
/// times a vertex distance) stays finite for vertices up to about 1e19 from the ray origin.
inline constexpr float kEdgeLimit = 18446744073709551616.0f;

template <int K>
struct TriangleHit {
    vbool<K> hit;
    vfloat<K> t, u, v; ///< distance and barycentrics of v1 (u) and v2 (v)
};

namespace detail {

template <int K>
struct EdgeFunctions {
    vfloat<K> u, v, w;
};

/// The edge functions of the sheared vertices, as watertight_hit forms them in float; the lanes
/// whose bit is set in `redo` recomputed in double and, out of float's comfortable range, brought
/// near 1 by a power of two (only their signs and ratios matter: t and the barycentrics are
/// quotients of linear forms in them). A lane's result does not depend on the others, so the
/// scalar test stays its oracle. Out of line and from the inputs alone: the rarely taken path
/// costs the test around it neither registers nor stores.
template <int K>
[[gnu::noinline]] EdgeFunctions<K> edges_in_double(const Vec3v<K>& a, const Vec3v<K>& b,
                                                   const Vec3v<K>& c, const vfloat<K>& sx,
                                                   const vfloat<K>& sy, std::uint32_t redo) {
    using F = vfloat<K>;
    const F ax = fma(-sx, a.z, a.x), ay = fma(-sy, a.z, a.y);
    const F bx = fma(-sx, b.z, b.x), by = fma(-sy, b.z, b.y);
    const F cx = fma(-sx, c.z, c.x), cy = fma(-sy, c.z, c.y);
    alignas(64) float lu[K], lv[K], lw[K];
    alignas(64) float lax[K], lay[K], lbx[K], lby[K], lcx[K], lcy[K];
    store(lu, cx * by - cy * bx), store(lv, ax * cy - ay * cx), store(lw, bx * ay - by * ax);
    store(lax, ax), store(lay, ay), store(lbx, bx), store(lby, by), store(lcx, cx), store(lcy, cy);
    for (int l = 0; l < K; ++l) {
        if (!(redo >> l & 1u)) continue;
        double du = double(lcx[l]) * lby[l] - double(lcy[l]) * lbx[l];
        double dv = double(lax[l]) * lcy[l] - double(lay[l]) * lcx[l];
        double dw = double(lbx[l]) * lay[l] - double(lby[l]) * lax[l];
        const double m = std::fmax(std::fabs(du), std::fmax(std::fabs(dv), std::fabs(dw)));
        if (m > 0 && std::isfinite(m) && (m > kEdgeLimit || m < 1.0 / kEdgeLimit)) {
            const int e = std::ilogb(m);
            du = std::ldexp(du, -e), dv = std::ldexp(dv, -e), dw = std::ldexp(dw, -e);
        }
        lu[l] = float(du), lv[l] = float(dv), lw[l] = float(dw);
    }
    return {load<K>(lu), load<K>(lv), load<K>(lw)};
}

} // namespace detail

/// The heart of the watertight test of Woop, Benthin and Wald, "Watertight Ray/Triangle
/// Intersection", JCGT 2(1) 2013, on K (ray, triangle) pairs: a, b, c are the vertices relative
/// to the ray origin, already permuted to (kx, ky, kz). In the ray's sheared space the edge
/// functions U, V, W decide inside/outside with consistent rounding on shared edges, so no ray
/// slips through a mesh between two triangles; where an edge function rounds to exactly 0 it is
/// recomputed in double, as the paper prescribes. Both faces are hit. Always inlined: where GCC
/// kept it out of line (the packet any-hit leaf loop, once the leaf had a second caller of the
/// test), the call and its spilled arguments cost 6-16% of the packet shadow rays' rate.
template <int K>
[[gnu::always_inline]] inline TriangleHit<K>
watertight_hit(const Vec3v<K>& a, const Vec3v<K>& b, const Vec3v<K>& c, const vfloat<K>& sx,
               const vfloat<K>& sy, const vfloat<K>& sz, const vfloat<K>& tmin,
               const vfloat<K>& tmax, const vbool<K>& active) {
    using F = vfloat<K>;
    const F ax = fma(-sx, a.z, a.x), ay = fma(-sy, a.z, a.y);
    const F bx = fma(-sx, b.z, b.x), by = fma(-sy, b.z, b.y);
    const F cx = fma(-sx, c.z, c.x), cy = fma(-sy, c.z, c.y);
    F u = cx * by - cy * bx;
    F v = ax * cy - ay * cx;
    F w = bx * ay - by * ax;

    const F zero(0.0f);
    // Edge functions beyond 2^64 (vertices more than about 4e9 from the origin of the ray) may
    // have overflowed, or t_scaled below may: those lanes are recomputed in double too, as are
    // those whose products underflowed to 0 (vertices within about 1e-20), and those below
    // 2^-64, whose t_scaled (an edge function times a vertex distance, 1e-36 at a scene 1e-18
    // across) underflows to 0 or loses its bits in subnormals; the double path brings them near
    // 1. The range is tested on det = u + v + w: where the signs agree (the only lanes that can
    // hit) |det| is |u| + |v| + |w|, and an inf or NaN edge function makes det inf or NaN, so
    // the sign test below never reads one. It is tested positively, against the live lanes'
    // bits, since NaN fails every compare. On the common path: an abs, two compares and a
    // movemask.
    F det = u + v + w;
    const F adet_float = abs(det);
    const vbool<K> in_range = (adet_float <= F(kEdgeLimit)) & (adet_float >= F(1.0f / kEdgeLimit));
    const std::uint32_t live = movemask(active);
    const std::uint32_t redo =
        (movemask((u == zero) | (v == zero) | (w == zero)) | ~movemask(in_range)) & live;
    if (redo) {
        const detail::EdgeFunctions<K> e = detail::edges_in_double<K>(a, b, c, sx, sy, redo);
        u = e.u, v = e.v, w = e.w;
        det = u + v + w;
    }

    // Inside: no two edge functions of opposite signs. Said positively (all >= 0 or all <= 0)
    // rather than as !(some < 0 & some > 0): a mask's negation costs several instructions on
    // AVX2, and a NaN edge function now fails the test instead of passing as if it were 0.
    const vbool<K> inside =
        ((u >= zero) & (v >= zero) & (w >= zero)) | ((u <= zero) & (v <= zero) & (w <= zero));
    const F t_scaled = fma(u, sz * a.z, fma(v, sz * b.z, w * (sz * c.z)));
    // Compare t against the interval without dividing: t = t_scaled / det, det of either sign.
    const F sign = copysign(F(1.0f), det);
    const F ts = t_scaled * sign, adet = abs(det);
    const vbool<K> hit = active & inside & (adet > zero) & (ts > tmin * adet) & (ts <= tmax * adet);
    // Most tests miss: the division is paid only when some lane hits (miss lanes' t, u, v are
    // unspecified).
    if (none(hit)) return {hit, zero, zero, zero};
    const F inv_det = F(1.0f) / det;
    const F t = t_scaled * inv_det;
    // The scaled comparison rounds differently from the division: t can come out at tmin (the
    // same hit found again by a ray restarted at it) or past tmax. The interval is (tmin, tmax].
    vbool<K> kept = hit & (t > tmin);
    kept = kept & (t <= tmax);
    return {kept, t, v * inv_det, w * inv_det};
}

/// K rays against one triangle.
template <int K>
inline TriangleHit<K> intersect_triangle(const TriangleRay<K>& r, const vbool<K>& active,
                                         const Vec3& v0, const Vec3& v1, const Vec3& v2) {
    auto permuted = [&](const Vec3& v) {
        if constexpr (K > 1) {
            if (r.uniform_kz >= 0) {
                return Vec3v<K>{vfloat<K>(v[r.uniform_kx]) - r.org[r.uniform_kx],
                                vfloat<K>(v[r.uniform_ky]) - r.org[r.uniform_ky],
                                vfloat<K>(v[r.uniform_kz]) - r.org[r.uniform_kz]};
            }
        }
        const Vec3v<K> p = Vec3v<K>(v) - r.org;
        return Vec3v<K>{TriangleRay<K>::component(p, r.kx), TriangleRay<K>::component(p, r.ky),
                        TriangleRay<K>::component(p, r.kz)};
    };
    return watertight_hit<K>(permuted(v0), permuted(v1), permuted(v2), r.sx, r.sy, r.sz, r.tmin,
                             r.tmax, active);
}

/// K rays sharing one permutation (r.uniform_kz >= 0) against one triangle whose coordinates
/// are given already permuted: a = (v0[kx], v0[ky], v0[kz]) and so on. The caller picks the
/// permuted coordinate arrays once for many triangles. Flattened: the coherent packets' leaf loop
/// runs this for every triangle, and the watertight test inlined into it saves a call per test.
template <int K>
[[gnu::always_inline, gnu::flatten]] inline TriangleHit<K>
intersect_triangle_permuted(const TriangleRay<K>& r, const vbool<K>& active, const Vec3& a,
                            const Vec3& b, const Vec3& c) {
    if (r.shared_origin) {
        const Vec3& s = r.shared_org;
        return watertight_hit<K>(Vec3v<K>(a - s), Vec3v<K>(b - s), Vec3v<K>(c - s), r.sx, r.sy,
                                 r.sz, r.tmin, r.tmax, active);
    }
    const Vec3v<K>& o = r.uniform_org;
    using F = vfloat<K>;
    return watertight_hit<K>(
        {F(a.x) - o.x, F(a.y) - o.y, F(a.z) - o.z}, {F(b.x) - o.x, F(b.y) - o.y, F(b.z) - o.z},
        {F(c.x) - o.x, F(c.y) - o.y, F(c.z) - o.z}, r.sx, r.sy, r.sz, r.tmin, r.tmax, active);
}

} // namespace pips
