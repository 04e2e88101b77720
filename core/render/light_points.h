#pragma once
// Points on an area light for a shading point's shadow rays: the 2D Sobol sequence, Owen
// scrambled by a hash of the shading point. Every prefix of 2^m points is a (0, m, 2)-net (one
// point in each of the 2^m boxes of every shape 2^-a x 2^-(m-a)), so a second pass that goes on
// from where the first stopped fills the gaps the first left instead of falling on its points,
// and the scramble makes every point uniform on the light, decorrelated between shading points.
// light_point is the scalar oracle of the K-lane light_points.

#include <array>
#include <cstdint>

#include "simd/vec3v.h"

namespace pips {

/// The most points one shading point's set may hold (the packet version reads a table).
inline constexpr std::uint32_t kMaxLightPoints = 1024;

/// Bits of x in reverse order (T: std::uint32_t or a packet of them).
template <class T>
constexpr T reverse_bits(T x) {
    x = (x << 16) | (x >> 16);
    x = ((x & T(0x00ff00ffu)) << 8) | ((x >> 8) & T(0x00ff00ffu));
    x = ((x & T(0x0f0f0f0fu)) << 4) | ((x >> 4) & T(0x0f0f0f0fu));
    x = ((x & T(0x33333333u)) << 2) | ((x >> 2) & T(0x33333333u));
    return ((x & T(0x55555555u)) << 1) | ((x >> 1) & T(0x55555555u));
}

/// A nested uniform (Owen) scramble of the binary fraction whose bits, reversed, are r: each
/// digit is flipped by a hash of the digits above it, so the scrambled set keeps the net's
/// strata. The hash is Laine and Karras' ("Stratified sampling for stochastic transparency",
/// EGSR 2011) with Vegdahl's constants ("Building a better LK hash", 2021): on the reversed
/// bits every step only carries upward. Returns the scrambled fraction, bits in order.
template <class T>
constexpr T owen_scramble_reversed(T r, std::uint32_t seed) {
    r ^= r * T(0x3d20adeau);
    r += T(seed);
    r *= T((seed >> 16) | 1u);
    r ^= r * T(0x05526c56u);
    r ^= r * T(0x53a22864u);
    return reverse_bits(r);
}

/// Sobol's second dimension at index i as a 32-bit binary fraction (its generator matrix is
/// Pascal's triangle mod 2); the first is the van der Corput sequence, reverse_bits(i).
constexpr std::uint32_t sobol_second(std::uint32_t i) {
    std::uint32_t t = 0;
    for (std::uint32_t v = 1u << 31; i != 0; i >>= 1, v ^= v >> 1)
        if (i & 1u) t ^= v;
    return t;
}

/// The scramble of one shading point's set (two independent seeds, one per coordinate).
struct LightSeeds {
    std::uint32_t s, t;
};

/// Point i of the scrambled set, in [0, 1)^2: 24 bits per coordinate, so every value is an
/// exact float.
struct LightPoint {
    float s, t;
};
constexpr LightPoint light_point(std::uint32_t i, LightSeeds seeds) {
    // The van der Corput fraction's bits reversed are i itself.
    const std::uint32_t s = owen_scramble_reversed(i, seeds.s);
    const std::uint32_t t = owen_scramble_reversed(reverse_bits(sobol_second(i)), seeds.t);
    return {float(s >> 8) * 0x1p-24f, float(t >> 8) * 0x1p-24f};
}

namespace detail {
/// reverse_bits(sobol_second(i)) for every i below kMaxLightPoints and a packet beyond, so that
/// a packet starting anywhere below kMaxLightPoints can be read whole (its tail masked off).
inline constexpr std::uint32_t kSobolTable = kMaxLightPoints + 16;
inline constexpr std::array<std::uint32_t, kSobolTable> kSobolSecondReversed = [] {
    std::array<std::uint32_t, kSobolTable> r{};
    for (std::uint32_t i = 0; i < kSobolTable; ++i) r[i] = reverse_bits(sobol_second(i));
    return r;
}();
inline constexpr std::array<std::uint32_t, 16> kLaneIndex = {0, 1, 2,  3,  4,  5,  6,  7,
                                                             8, 9, 10, 11, 12, 13, 14, 15};
} // namespace detail

/// Points first .. first + K - 1 of the scrambled set, lane by lane light_point's, bit for bit;
/// first must be below kMaxLightPoints.
template <int K>
struct LightPoints {
    vfloat<K> s, t;
};
template <int K>
inline LightPoints<K> light_points(std::uint32_t first, LightSeeds seeds) {
    if constexpr (K == 1) {
        const LightPoint p = light_point(first, seeds);
        return {p.s, p.t};
    } else {
        using Arch = typename vfloat<K>::arch_type;
        using U = xsimd::batch<std::uint32_t, Arch>;
        static_assert(K <= int(detail::kLaneIndex.size()));
        const U i = U::load_unaligned(detail::kLaneIndex.data()) + U(first);
        const U s = owen_scramble_reversed(i, seeds.s) >> 8;
        const U t = owen_scramble_reversed(
                        U::load_unaligned(detail::kSobolSecondReversed.data() + first), seeds.t) >>
                    8;
        // Below 2^24: exact as signed integers, and as floats.
        const vfloat<K> unit(0x1p-24f);
        using I = xsimd::batch<std::int32_t, Arch>;
        return {xsimd::to_float(xsimd::bitwise_cast<I>(s)) * unit,
                xsimd::to_float(xsimd::bitwise_cast<I>(t)) * unit};
    }
}

} // namespace pips
