#pragma once
// Arithmetic with defined edge cases: fma, min/max (NaN rule), abs, sqrt, rcp, reductions.
//
// Every function has a scalar overload (K = 1) and a packet overload with the same meaning, so
// that a kernel template gives the same answer lane by lane in both; tests/simd/ checks that on
// random inputs including inf, NaN, denormals and -0.

#include <cmath>
#include <limits>

#include "simd/mask.h"

namespace pips {

inline constexpr float kInf = std::numeric_limits<float>::infinity();

// ---- scalar (K = 1) -------------------------------------------------------------------------

inline float fma(float a, float b, float c) {
    return std::fma(a, b, c);
}
/// a < b ? a : b. When either is NaN the result is b, in scalar and packet code alike (the rule
/// of x86 minps); kernels rely on it to let a NaN distance lose against a finite bound.
inline float min(float a, float b) {
    return a < b ? a : b;
}
/// a > b ? a : b; b when either is NaN.
inline float max(float a, float b) {
    return a > b ? a : b;
}
inline float abs(float a) {
    return std::fabs(a);
}
inline float sqrt(float a) {
    return std::sqrt(a);
}
inline float pow(float base, float exponent) {
    return std::pow(base, exponent);
}
inline float copysign(float magnitude, float sign) {
    return std::copysign(magnitude, sign);
}
/// The reciprocal; the scalar instance is the exact 1 / a the packet one approximates.
inline float rcp(float a) {
    return 1.0f / a;
}
inline bool is_nan(float a) {
    return std::isnan(a);
}
inline bool is_finite(float a) {
    return std::isfinite(a);
}
inline float reduce_add(float a) {
    return a;
}
inline float reduce_min(float a) {
    return std::isnan(a) ? kInf : a;
}
inline float reduce_max(float a) {
    return std::isnan(a) ? -kInf : a;
}

// ---- packets ----------------------------------------------------------------------------------

/// a * b + c with one rounding. xsimd 8.1 fuses it on AVX2 but computes a * b + c unfused on
/// AVX-512 (its generic kernel), so that one register kind gets the intrinsic here.
template <class A>
inline xsimd::batch<float, A> fma(const xsimd::batch<float, A>& a, const xsimd::batch<float, A>& b,
                                  const xsimd::batch<float, A>& c) {
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>)
        return _mm512_fmadd_ps(a, b, c);
    else
        return xsimd::fma(a, b, c);
}
/// The x86 min/max instructions return their second operand when either is NaN (and when the
/// operands compare equal), which is exactly a < b ? a : b: one instruction instead of the
/// compare and blend that xsimd's select compiles to.
template <class A>
inline xsimd::batch<float, A> min(const xsimd::batch<float, A>& a,
                                  const xsimd::batch<float, A>& b) {
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>)
        return _mm512_min_ps(a, b);
    else if constexpr (std::is_base_of_v<xsimd::avx, A>)
        return _mm256_min_ps(a, b);
    else
        return xsimd::select(a < b, a, b);
}
template <class A>
inline xsimd::batch<float, A> max(const xsimd::batch<float, A>& a,
                                  const xsimd::batch<float, A>& b) {
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>)
        return _mm512_max_ps(a, b);
    else if constexpr (std::is_base_of_v<xsimd::avx, A>)
        return _mm256_max_ps(a, b);
    else
        return xsimd::select(a > b, a, b);
}
template <class A>
inline xsimd::batch<std::int32_t, A> min(const xsimd::batch<std::int32_t, A>& a,
                                         const xsimd::batch<std::int32_t, A>& b) {
    return xsimd::min(a, b);
}
template <class A>
inline xsimd::batch<std::int32_t, A> max(const xsimd::batch<std::int32_t, A>& a,
                                         const xsimd::batch<std::int32_t, A>& b) {
    return xsimd::max(a, b);
}
template <class A>
inline xsimd::batch<float, A> abs(const xsimd::batch<float, A>& a) {
    return xsimd::abs(a);
}
template <class A>
inline xsimd::batch<float, A> sqrt(const xsimd::batch<float, A>& a) {
    return xsimd::sqrt(a);
}
/// base^exponent for base > 0 (xsimd's, within a few ulp of std::pow; not bit for bit).
template <class A>
inline xsimd::batch<float, A> pow(const xsimd::batch<float, A>& base,
                                  const xsimd::batch<float, A>& exponent) {
    return xsimd::pow(base, exponent);
}
template <class A>
inline xsimd::batch<float, A> copysign(const xsimd::batch<float, A>& magnitude,
                                       const xsimd::batch<float, A>& sign) {
    return xsimd::copysign(magnitude, sign);
}
/// Note: xsimd 8.1 compiles packet `a != b` to an *ordered* compare (_CMP_NEQ_OQ), so a NaN
/// lane gives false where scalar C++ gives true. Kernels shared by K = 1 and packets must not
/// test NaN with !=; they use is_nan (tests/simd/arith_test.cpp pins both behaviours).
template <class A>
inline xsimd::batch_bool<float, A> is_nan(const xsimd::batch<float, A>& a) {
    return xsimd::isnan(a);
}
template <class A>
inline xsimd::batch_bool<float, A> is_finite(const xsimd::batch<float, A>& a) {
    return xsimd::abs(a) < xsimd::batch<float, A>(kInf);
}

/// The reciprocal from the hardware estimate (rcp14 on AVX-512, rcpps on AVX/SSE) and one
/// Newton-Raphson step r' = r + r (1 - a r), which brings it within 2 ulp of 1 / a for normal a.
/// Where the estimate is +-inf or +-0 (a = +-0, +-inf, or a denormal the estimate flushes) the
/// Newton step would make NaN from 0 * inf, so those lanes keep the estimate: rcp(+-0) = +-inf and
/// rcp(+-inf) = +-0 exactly as 1 / a, and NaN stays NaN. At the ends of the range the estimate
/// may flush: rcpps (AVX2) treats denormal a as zero (+-inf) and returns +-0 where 1 / a is below
/// 2^-125; rcp14 (AVX-512) handles both. Traversal only needs the signs and infinities right.
template <class A>
inline xsimd::batch<float, A> rcp(const xsimd::batch<float, A>& a) {
    using F = xsimd::batch<float, A>;
    const F r = xsimd::reciprocal(a);
    const F refined = fma(r, fma(-a, r, F(1.0f)), r);
    const auto keep_estimate = (r == F(0.0f)) | (xsimd::abs(r) == F(kInf));
    return xsimd::select(keep_estimate, r, refined);
}

/// Sum of the lanes (xsimd's hadd; the order of additions is the ISA's, not lane order).
template <class A>
inline float reduce_add(const xsimd::batch<float, A>& a) {
    return xsimd::hadd(a);
}
/// Smallest lane that is not NaN; +inf when all are NaN. Exact, so independent of order (but for
/// the sign of a zero result when both -0 and +0 are present).
template <class A>
inline float reduce_min(const xsimd::batch<float, A>& a) {
    using F = xsimd::batch<float, A>;
    const F x = xsimd::select(xsimd::isnan(a), F(kInf), a);
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>) {
        return _mm512_reduce_min_ps(x);
    } else if constexpr (std::is_base_of_v<xsimd::avx, A>) {
        __m128 m = _mm_min_ps(_mm256_castps256_ps128(x), _mm256_extractf128_ps(x, 1));
        m = _mm_min_ps(m, _mm_movehl_ps(m, m));
        m = _mm_min_ss(m, _mm_shuffle_ps(m, m, 1));
        return _mm_cvtss_f32(m);
    } else {
        alignas(64) float lanes[F::size];
        x.store_aligned(lanes);
        float m = kInf;
        for (float v : lanes) m = min(v, m);
        return m;
    }
}
/// Largest lane that is not NaN; -inf when all are NaN.
template <class A>
inline float reduce_max(const xsimd::batch<float, A>& a) {
    using F = xsimd::batch<float, A>;
    const F x = xsimd::select(xsimd::isnan(a), F(-kInf), a);
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>) {
        return _mm512_reduce_max_ps(x);
    } else if constexpr (std::is_base_of_v<xsimd::avx, A>) {
        __m128 m = _mm_max_ps(_mm256_castps256_ps128(x), _mm256_extractf128_ps(x, 1));
        m = _mm_max_ps(m, _mm_movehl_ps(m, m));
        m = _mm_max_ss(m, _mm_shuffle_ps(m, m, 1));
        return _mm_cvtss_f32(m);
    } else {
        alignas(64) float lanes[F::size];
        x.store_aligned(lanes);
        float m = -kInf;
        for (float v : lanes) m = max(v, m);
        return m;
    }
}

} // namespace pips
