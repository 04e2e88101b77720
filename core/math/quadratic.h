#pragma once
// Roots of a t^2 + b t + c = 0 without catastrophic cancellation, scalar and packet.

#include "simd/simd.h"

namespace pips {

/// a * b - c * d to within 1.5 ulp, even when the two products nearly cancel: the error of c * d
/// is recovered with an fma (Kahan's algorithm; see Jeannerod, Louvet and Muller, "Further
/// analysis of Kahan's algorithm for the accurate computation of 2x2 determinants", 2013).
template <class F>
inline F difference_of_products(const F& a, const F& b, const F& c, const F& d) {
    const F cd = c * d;
    const F err = fma(-c, d, cd);
    const F dop = fma(a, b, -cd);
    return dop + err;
}

template <int K>
struct QuadraticRoots {
    vbool<K> real; ///< lanes with real roots (discriminant >= 0)
    vfloat<K> t0;  ///< smaller root, where real
    vfloat<K> t1;  ///< larger root, where real
};

/// Roots given the discriminant b^2 - 4ac, for callers that can compute it better than from the
/// coefficients (a ray far from a small sphere: Haines et al., "Precision Improvements for
/// Ray/Sphere Intersection", Ray Tracing Gems ch. 7). The larger-magnitude root comes from
/// q = -(b + sign(b) sqrt(disc)) / 2 and the other from c / q, so neither subtracts nearly equal
/// numbers (Press et al., Numerical Recipes, 5.6). a = 0 falls back to the linear root -c / b.
template <int K>
inline QuadraticRoots<K> solve_quadratic(const vfloat<K>& a, const vfloat<K>& b, const vfloat<K>& c,
                                         const vfloat<K>& discriminant) {
    const vfloat<K> zero(0.0f);
    const vbool<K> real = discriminant >= zero;
    const vfloat<K> root = sqrt(max(discriminant, zero));
    const vfloat<K> q = vfloat<K>(-0.5f) * (b + copysign(root, b));
    // q = 0 only when b = 0 and disc = 0, i.e. c = 0: the double root 0.
    const vfloat<K> r0 = select(q == zero, zero, q / a);
    const vfloat<K> r1 = select(q == zero, zero, c / q);
    const vfloat<K> linear = -c / b;
    const vbool<K> is_linear = a == zero;
    QuadraticRoots<K> out;
    out.real = select(is_linear, abs(b) > zero, real);
    out.t0 = select(is_linear, linear, min(r0, r1));
    out.t1 = select(is_linear, linear, max(r0, r1));
    return out;
}

/// Roots of a t^2 + b t + c = 0 with the discriminant from difference_of_products, whose sign is
/// right whenever the exact discriminant of the float coefficients is nonzero.
template <int K>
inline QuadraticRoots<K> solve_quadratic(const vfloat<K>& a, const vfloat<K>& b,
                                         const vfloat<K>& c) {
    return solve_quadratic<K>(a, b, c, difference_of_products(b, b, vfloat<K>(4.0f) * a, c));
}

} // namespace pips
