#include <cmath>
#include <cstdint>
#include <limits>

#include "core/image/srgb.h"

#include "catch2/catch.hpp"

using pips::linear_to_srgb;
using pips::srgb8_to_linear;
using pips::srgb_to_linear;
using pips::to_srgb8;

TEST_CASE("sRGB curve: known points", "[srgb]") {
    CHECK(linear_to_srgb(0.0f) == 0.0f);
    CHECK(srgb_to_linear(0.0f) == 0.0f);
    CHECK(linear_to_srgb(1.0f) == Approx(1.0).margin(1e-7));
    CHECK(srgb_to_linear(1.0f) == Approx(1.0).margin(1e-7));
    // 1.055 * 0.5^(1/2.4) - 0.055 = 0.7353569830...
    CHECK(linear_to_srgb(0.5f) == Approx(0.735357).margin(1e-6));
    CHECK(srgb_to_linear(0.735357f) == Approx(0.5).margin(1e-6));
    CHECK(srgb_to_linear(0.5f) == Approx(0.2140411).margin(1e-6));
    // The linear segment below the knee.
    CHECK(linear_to_srgb(0.001f) == Approx(0.01292).epsilon(1e-6));
    CHECK(srgb_to_linear(0.02f) == Approx(0.02 / 12.92).epsilon(1e-6));
    // Not clamped: the linear segment goes on below 0, the power segment above 1.
    CHECK(linear_to_srgb(-0.001f) == Approx(-0.01292).epsilon(1e-6));
    CHECK(linear_to_srgb(2.0f) == Approx(1.055 * std::pow(2.0, 1 / 2.4) - 0.055).epsilon(1e-6));
    CHECK(std::isnan(linear_to_srgb(std::numeric_limits<float>::quiet_NaN())));
    CHECK(std::isnan(srgb_to_linear(std::numeric_limits<float>::quiet_NaN())));
}

TEST_CASE("sRGB curve: continuous at the knees", "[srgb]") {
    // The standard's segments meet only to within 3e-8 (the power segment starts that much lower,
    // so the curve is not quite monotonic there); one float step either side adds ~1e-9.
    const float knee = 0.0031308f;
    const float below = std::nextafter(knee, 0.0f), above = std::nextafter(knee, 1.0f);
    CHECK(std::abs(linear_to_srgb(above) - linear_to_srgb(below)) < 1e-7f);
    const float srgb_knee = 0.04045f;
    const float s_below = std::nextafter(srgb_knee, 0.0f),
                s_above = std::nextafter(srgb_knee, 1.0f);
    CHECK(std::abs(srgb_to_linear(s_above) - srgb_to_linear(s_below)) < 1e-7f);
    CHECK(srgb_to_linear(s_below) < srgb_to_linear(s_above));
}

TEST_CASE("sRGB curve: round trips within 1e-6 relative over [0,1]", "[srgb]") {
    double worst_linear = 0.0, worst_srgb = 0.0;
    const int n = 100000;
    for (int i = 1; i <= n; ++i) {
        const float x = float(i) / float(n);
        worst_linear =
            std::max(worst_linear, std::abs(double(srgb_to_linear(linear_to_srgb(x))) - x) / x);
        worst_srgb =
            std::max(worst_srgb, std::abs(double(linear_to_srgb(srgb_to_linear(x))) - x) / x);
    }
    CHECK(worst_linear <= 1e-6);
    CHECK(worst_srgb <= 1e-6);
    CHECK(srgb_to_linear(linear_to_srgb(0.0f)) == 0.0f);
}

TEST_CASE("8-bit sRGB: every code round-trips exactly", "[srgb]") {
    int mismatches = 0, not_increasing = 0, not_table = 0;
    for (int code = 0; code < 256; ++code) {
        const float linear = srgb8_to_linear(std::uint8_t(code));
        if (to_srgb8(linear) != code) ++mismatches;
        if (linear != srgb_to_linear(float(code) / 255.0f)) ++not_table;
        if (code > 0 && !(linear > srgb8_to_linear(std::uint8_t(code - 1)))) ++not_increasing;
    }
    CHECK(mismatches == 0);
    CHECK(not_table == 0);
    CHECK(not_increasing == 0);
    CHECK(srgb8_to_linear(0) == 0.0f);
    CHECK(srgb8_to_linear(255) == Approx(1.0).margin(1e-7));
}

TEST_CASE("8-bit sRGB: rounding, clamping and NaN", "[srgb]") {
    // Rounds to nearest: 10.4 and 10.6 code units.
    CHECK(to_srgb8(srgb_to_linear(10.4f / 255.0f)) == 10);
    CHECK(to_srgb8(srgb_to_linear(10.6f / 255.0f)) == 11);
    CHECK(to_srgb8(0.5f) == 188); // 0.735357 * 255 = 187.52
    CHECK(to_srgb8(0.0f) == 0);
    CHECK(to_srgb8(1.0f) == 255);
    CHECK(to_srgb8(-0.5f) == 0);
    CHECK(to_srgb8(-std::numeric_limits<float>::infinity()) == 0);
    CHECK(to_srgb8(1.5f) == 255);
    CHECK(to_srgb8(std::numeric_limits<float>::infinity()) == 255);
    CHECK(to_srgb8(std::numeric_limits<float>::quiet_NaN()) == 0);
    CHECK(to_srgb8(std::nextafter(1.0f, 0.0f)) == 255);
    CHECK(to_srgb8(std::numeric_limits<float>::denorm_min()) == 0);
}
