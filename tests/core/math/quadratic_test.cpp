// core/math/quadratic.h: stable roots on hard cases, against long double references.

#include <cmath>
#include <random>

#include "core/math/quadratic.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;
using LD = long double;

namespace {

/// Exact-ish roots of the float coefficients, in long double.
struct Reference {
    bool real;
    LD t0, t1;
};
Reference reference_roots(float a, float b, float c) {
    const LD disc = LD(b) * b - 4.0L * a * c;
    if (disc < 0) return {false, 0, 0};
    const LD q = -0.5L * (b + std::copysign(std::sqrt(disc), LD(b)));
    LD r0 = q / a, r1 = c / q;
    if (r0 > r1) std::swap(r0, r1);
    return {true, r0, r1};
}

/// Relative error of a root, with an absolute floor for roots near zero.
double relative_error(float got, LD want, LD floor) {
    return double(std::fabs(LD(got) - want) / std::max(std::fabs(want), floor));
}

} // namespace

TEST_CASE("difference_of_products is accurate where the naive form cancels", "[math][quadratic]") {
    // (1 + 2^-12)^2 - (1 + 2^-11) * 1 = 2^-24 exactly; the naive float product rounds it away.
    const float x = 1.0f + std::ldexp(1.0f, -12), y = 1.0f + std::ldexp(1.0f, -11);
    CHECK(difference_of_products(x, x, y, 1.0f) == std::ldexp(1.0f, -24));
    volatile float xx = x * x;
    CHECK(xx - y == 0.0f);
}

TEST_CASE("roots are accurate across magnitudes 1e-6 to 1e7", "[math][quadratic]") {
    std::mt19937 rng(71);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (float mag : {1e-6f, 1e-3f, 1.0f, 1e3f, 1e5f, 1e7f}) {
        for (int i = 0; i < 2000; ++i) {
            const float r0 = u(rng) * mag, r1 = u(rng) * mag, a = std::fabs(u(rng)) + 0.1f;
            // a (t - r0)(t - r1), rounded to float coefficients.
            const float b = -a * (r0 + r1), c = a * r0 * r1;
            const Reference ref = reference_roots(a, b, c);
            const auto roots = solve_quadratic<1>(a, b, c);
            INFO("mag " << mag << " a " << a << " b " << b << " c " << c);
            REQUIRE(roots.real == ref.real);
            if (!ref.real) continue;
            // Separated roots: a few ulp. (Near-double roots are ill-conditioned; see below.)
            if (std::fabs(ref.t1 - ref.t0) > 1e-2L * mag) {
                CHECK(relative_error(roots.t0, ref.t0, 1e-3L * mag) < 1e-5);
                CHECK(relative_error(roots.t1, ref.t1, 1e-3L * mag) < 1e-5);
            }
        }
    }
}

TEST_CASE("the small root survives when b^2 dwarfs 4ac", "[math][quadratic]") {
    // t^2 - 1e7 t + 1 = 0: roots 1e-7 and 1e7. The textbook (-b + sqrt(disc)) / 2a gives 0.
    const auto roots = solve_quadratic<1>(1.0f, -1e7f, 1.0f);
    REQUIRE(roots.real);
    CHECK(std::fabs(roots.t0 - 1e-7f) < 1e-13f);
    CHECK(std::fabs(roots.t1 - 1e7f) < 1.0f);
    const float naive = (1e7f - std::sqrt(1e14f - 4.0f)) / 2.0f;
    CHECK(naive == 0.0f);
}

TEST_CASE("near-zero discriminants get the right sign", "[math][quadratic]") {
    // Nearly tangent: t^2 + b t + c with 4c within an ulp or two of b^2. The sign of the exact
    // discriminant of the float coefficients decides hit or miss; the float product b * b has
    // already rounded that sign away, so the naive b * b - 4 c gets about half of these wrong.
    std::mt19937 rng(72);
    std::uniform_real_distribution<float> u(0.5f, 2.0f);
    int naive_wrong = 0, tested = 0;
    for (int i = 0; i < 5000; ++i) {
        const float b = u(rng) * std::pow(10.0f, float(i % 8) - 3.0f);
        float c = (b * b) * 0.25f;
        for (int k = 0; k < i % 3; ++k) c = std::nextafter(c, (i & 8) ? 0.0f : 1e30f);
        const LD exact = LD(b) * b - 4.0L * c;
        if (exact == 0) continue;
        ++tested;
        const auto roots = solve_quadratic<1>(1.0f, b, c);
        INFO("b " << b << " c " << c << " exact discriminant " << double(exact));
        CHECK(roots.real == (exact > 0));
        naive_wrong += ((b * b - 4.0f * c) >= 0.0f) != (exact > 0);
    }
    CHECK(tested > 1000);
    CHECK(naive_wrong > 100); // the naive discriminant does get these wrong
    // An exact double root.
    const auto d = solve_quadratic<1>(1.0f, -6.0f, 9.0f);
    REQUIRE(d.real);
    CHECK(d.t0 == 3.0f);
    CHECK(d.t1 == 3.0f);
}

TEST_CASE("degenerate coefficients: a = 0, b = c = 0, no real roots", "[math][quadratic]") {
    const auto lin = solve_quadratic<1>(0.0f, 2.0f, -4.0f);
    REQUIRE(lin.real);
    CHECK(lin.t0 == 2.0f);
    CHECK(lin.t1 == 2.0f);
    CHECK_FALSE(solve_quadratic<1>(0.0f, 0.0f, 1.0f).real);
    const auto zero = solve_quadratic<1>(1.0f, 0.0f, 0.0f);
    REQUIRE(zero.real);
    CHECK(zero.t0 == 0.0f);
    CHECK(zero.t1 == 0.0f);
    CHECK_FALSE(solve_quadratic<1>(1.0f, 0.0f, 1.0f).real);
}

TEST_CASE("a unit sphere 1e5 away: hit points lie on it with the geometric discriminant",
          "[math][quadratic]") {
    // Ray from the origin toward a sphere of radius 1 centred 1e5 away. With f = o - centre and
    // unit d: b = 2 f.d, c = f.f - r^2, and disc = 4 (r^2 - |f - (f.d) d|^2) (Haines et al.).
    // c alone has lost r^2 (1e10 - 1 rounds to 1e10), so b^2 - 4c cannot see the sphere.
    const Vec3 centre{1e5f, 0, 0};
    const float r = 1.0f;
    for (float impact : {0.0f, 0.5f, 0.9f, 0.999f, 1.001f, 1.5f}) {
        const Vec3 o{0, 0, 0};
        const Vec3 d = normalize(Vec3{1e5f, impact, 0});
        const Vec3 f = o - centre;
        const float fd = dot(f, d);
        const Vec3 perp = f - d * fd;
        const float disc = 4.0f * (r * r - dot(perp, perp));
        const auto roots = solve_quadratic<1>(1.0f, 2.0f * fd, dot(f, f) - r * r, disc);
        INFO("impact parameter " << impact);
        // d is normalised from (1e5, impact): the true impact parameter is impact * (1 - tiny).
        REQUIRE(roots.real == (impact < 1.0f));
        if (!roots.real) continue;
        for (float t : {roots.t0, roots.t1}) {
            const Vec3 p = o + d * t;
            // Coordinates near 1e5 have ulp 2^-7: the point is on the sphere to a few of those.
            CHECK(std::fabs(double(length(p - centre)) - r) < 0.03);
        }
        CHECK(roots.t0 < roots.t1 + 1e-3f);
    }
}

TEMPLATE_LIST_TEST_CASE("packet roots equal scalar roots lane by lane", "[math][quadratic]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    std::mt19937 rng(73);
    std::uniform_real_distribution<float> u(-10.0f, 10.0f);
    alignas(64) float a[16], b[16], c[16];
    for (int round = 0; round < 200; ++round) {
        for (int l = 0; l < K; ++l) {
            a[l] = (l % 5 == 0) ? 0.0f : u(rng);
            b[l] = (l % 7 == 0) ? 0.0f : u(rng);
            c[l] = u(rng);
        }
        const auto roots = solve_quadratic<K>(load<K>(a), load<K>(b), load<K>(c));
        for (int l = 0; l < K; ++l) {
            const auto s = solve_quadratic<1>(a[l], b[l], c[l]);
            CHECK(lane(roots.real, l) == s.real);
            if (s.real) {
                CHECK(lane(roots.t0, l) == s.t0);
                CHECK(lane(roots.t1, l) == s.t1);
            }
        }
    }
}
