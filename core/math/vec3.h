#pragma once
// Vec3 (the scalar Vec3v<1> of simd/) and the scalar helpers geometry and shading need.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "simd/vec3v.h"

namespace pips {

/// The power of two nearest below x (x in [p, 2p)), for x > 0 and finite; 1 otherwise. Exponents
/// stay within [-126, 126], so that the power and its reciprocal are both normal floats.
/// Multiplying by a power of two is exact, so a computation done in units of it rounds exactly
/// as the unscaled one wherever that one neither overflows nor underflows: scaling changes only
/// the extreme cases, and changes them from inf or 0 to the right answer.
/// Read off the exponent bits, not through ilogb and ldexp: kernels call it once per test.
inline float power_of_two_below(float x) {
    if (!(x > 0.0f) || !(x <= std::numeric_limits<float>::max())) return 1.0f;
    // The biased exponent, 1 .. 253 (2^-126 .. 2^126); a subnormal x (exponent bits 0) gives 1.
    const std::uint32_t e = std::clamp(std::bit_cast<std::uint32_t>(x) >> 23, 1u, 253u);
    return std::bit_cast<float>(e << 23);
}

/// power_of_two_below(x) and its reciprocal, both from the exponent bits (no division: kernels
/// call this once per test).
inline void power_of_two_below(float x, float& unit, float& inv) {
    unit = power_of_two_below(x);
    inv = std::bit_cast<float>((254u << 23) - std::bit_cast<std::uint32_t>(unit));
}

/// Per lane, the power of two 2^e with m in [2^e, 2^(e+1)) for a positive normal m, e clamped to
/// [-126, 126] so that its reciprocal, also returned, is a normal float too (0 gives 2^-126, inf
/// and NaN 2^126). m must have its sign bit clear (a max of abs values). Scaling by either is
/// exact: the packet form of power_of_two_below, for kernels that rescale one ray at a time.
template <int K>
inline void power_of_two_units(const vfloat<K>& m, vfloat<K>& unit, vfloat<K>& inv) {
    const vint<K> e = min(max(float_as_int(m) >> 23, vint<K>(1)), vint<K>(253));
    unit = int_as_float(e << 23);
    inv = int_as_float((vint<K>(254) - e) << 23);
}

/// |v|^2 between these has neither overflowed nor lost bits to underflow (2^-100, 2^100).
inline constexpr float kNormalizeLow = 0x1p-100f;
inline constexpr float kNormalizeHigh = 0x1p100f;

/// v / |v| for a v of any finite magnitude: v is first scaled by a power of two that brings its
/// largest component near 1, so |v|^2 neither overflows (components above about 1.8e19) nor
/// underflows (below about 1e-19). For every other v the result is normalize(v), bit for bit.
/// The zero vector still gives NaN, as normalize does. K = 1 is the scalar twin.
template <int K>
inline Vec3v<K> normalize_scaled(const Vec3v<K>& v) {
    // Almost always |v|^2 is a normal float: then normalize itself (the same bits either way).
    const vfloat<K> d = dot(v, v);
    if (all((d >= vfloat<K>(kNormalizeLow)) & (d <= vfloat<K>(kNormalizeHigh)))) return v / sqrt(d);
    vfloat<K> unit, inv;
    power_of_two_units<K>(max(abs(v.x), max(abs(v.y), abs(v.z))), unit, inv);
    return normalize(v * inv);
}

/// Index of the largest component (0, 1 or 2); ties go to the lower index.
inline int max_dimension(const Vec3& v) {
    return v.x >= v.y ? (v.x >= v.z ? 0 : 2) : (v.y >= v.z ? 1 : 2);
}
inline float max_component(const Vec3& v) {
    return std::fmax(v.x, std::fmax(v.y, v.z));
}
inline float min_component(const Vec3& v) {
    return std::fmin(v.x, std::fmin(v.y, v.z));
}

/// The direction of a x b, not normalised, with a and b in units of a power of two near their
/// largest component: bit for bit the plain cross product's direction (a power-of-two multiple of
/// it) for ordinary vectors, and neither inf (components of 1e20, whose products overflow) nor
/// zero (components of 1e-30, whose products underflow) for extreme ones.
inline Vec3 cross_direction(const Vec3& a, const Vec3& b) {
    float unit, inv;
    power_of_two_below(max_component(max(abs(a), abs(b))), unit, inv);
    return cross(a * inv, b * inv);
}

/// Two unit vectors that make (t, b, n) a right-handed orthonormal basis for a unit n, without a
/// branch on a threshold: Duff et al., "Building an Orthonormal Basis, Revisited", JCGT 6(1) 2017.
inline void orthonormal_basis(const Vec3& n, Vec3& t, Vec3& b) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    t = {1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x};
    b = {c, sign + n.y * n.y * a, -n.y};
}

} // namespace pips
