#pragma once
// The sRGB transfer curve, IEC 61966-2-1:1999 section 5.2 (the exact piecewise form, not a gamma
// 2.2 approximation), and 8-bit sRGB codes.

#include <array>
#include <cmath>
#include <cstdint>

namespace pips {

/// sRGB-encoded value to linear. Not clamped: values outside [0,1] follow the same formulas
/// (negative ones stay on the linear segment); NaN gives NaN.
inline float srgb_to_linear(float srgb) {
    // Evaluated in double so that a round trip through linear_to_srgb stays within one float ulp
    // or so of the input.
    const double s = srgb;
    if (s <= 0.04045) return float(s / 12.92);
    return float(std::pow((s + 0.055) / 1.055, 2.4));
}

/// Linear value to sRGB-encoded. Not clamped, like srgb_to_linear. The standard's two segments
/// meet at 0.0031308 only to within 3e-8 (the power segment starts that much lower), far below
/// what 8 or 16 bits resolve.
inline float linear_to_srgb(float linear) {
    const double l = linear;
    if (l <= 0.0031308) return float(l * 12.92);
    return float(1.055 * std::pow(l, 1.0 / 2.4) - 0.055);
}

/// Linear value to the nearest 8-bit sRGB code: clamped to [0,1] first, NaN gives 0.
inline std::uint8_t to_srgb8(float linear) {
    if (!(linear > 0.0f)) return 0; // also catches NaN
    if (linear >= 1.0f) return 255;
    return std::uint8_t(linear_to_srgb(linear) * 255.0f + 0.5f);
}

/// 8-bit sRGB code to linear, srgb_to_linear(code / 255) from a table built on first use.
inline float srgb8_to_linear(std::uint8_t code) {
    // std::pow is not constexpr, so the table is a function-local static: built once, thread-safe,
    // and shared by every translation unit because the function is inline.
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[std::size_t(i)] = srgb_to_linear(float(i) / 255.0f);
        return t;
    }();
    return table[code];
}

} // namespace pips
