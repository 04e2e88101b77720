#pragma once
// Test inputs for lane-by-lane comparisons: the special values first, then random floats whose
// exponents span the whole range, so that every packet of a sweep meets some edge case.

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace pips::test {

inline std::vector<float> special_floats() {
    using L = std::numeric_limits<float>;
    return {0.0f,
            -0.0f,
            1.0f,
            -1.0f,
            L::infinity(),
            -L::infinity(),
            L::quiet_NaN(),
            -L::quiet_NaN(),
            L::denorm_min(),
            -L::denorm_min(),
            1e-40f,
            -3e-39f,
            L::min(),
            -L::min(),
            L::max(),
            -L::max(),
            0.5f,
            2.0f,
            1e-6f,
            -1e-6f,
            1e7f,
            -1e7f,
            3.0f,
            -7.25f,
            std::nextafter(1.0f, 2.0f),
            std::nextafter(1.0f, 0.0f),
            1e30f,
            -1e-30f,
            std::ldexp(1.0f, 126),
            -std::ldexp(1.0f, 127),
            std::ldexp(1.0f, -125),
            65504.0f};
}

/// Floats with a random sign, a random exponent in [min_exp, max_exp] and a random mantissa.
inline std::vector<float> random_floats(std::size_t n, std::uint32_t seed, int min_exp = -40,
                                        int max_exp = 40) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> exponent(min_exp, max_exp);
    std::uniform_real_distribution<float> mantissa(1.0f, 2.0f);
    std::vector<float> v(n);
    for (float& x : v) x = ((rng() & 1) ? -1.0f : 1.0f) * std::ldexp(mantissa(rng), exponent(rng));
    return v;
}

/// Specials followed by random floats, padded to a multiple of 16 lanes.
inline std::vector<float> float_cases(std::size_t random_count, std::uint32_t seed) {
    std::vector<float> v = special_floats();
    const auto r = random_floats(random_count, seed);
    v.insert(v.end(), r.begin(), r.end());
    while (v.size() % 16) v.push_back(1.0f);
    return v;
}

/// Bitwise identity, with every NaN equal to every NaN (payloads are not part of the contract).
inline bool same_float(float a, float b) {
    if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

/// Distance in units in the last place between two finite floats of the same sign.
inline std::int64_t ulp_distance(float a, float b) {
    const auto ia = std::int64_t(std::bit_cast<std::int32_t>(a));
    const auto ib = std::int64_t(std::bit_cast<std::int32_t>(b));
    return ia > ib ? ia - ib : ib - ia;
}

} // namespace pips::test
