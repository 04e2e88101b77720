// core/render/light_points.h: the scrambled Sobol points area lights aim their shadow rays at.

#include <array>
#include <cstdint>
#include <cstring>
#include <set>

#include "core/render/light_points.h"
#include "core/render/sample_hash.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

/// Whether points [0, 2^m) of the set put exactly one point in every box 2^-a x 2^-(m - a).
bool is_net(LightSeeds seeds, int m) {
    const std::uint32_t n = 1u << m;
    for (int a = 0; a <= m; ++a) {
        std::set<std::uint32_t> boxes;
        for (std::uint32_t i = 0; i < n; ++i) {
            const LightPoint p = light_point(i, seeds);
            const std::uint32_t bx = std::uint32_t(p.s * float(1u << a));
            const std::uint32_t by = std::uint32_t(p.t * float(1u << (m - a)));
            boxes.insert(bx << 16 | by);
        }
        if (boxes.size() != n) return false;
    }
    return true;
}

} // namespace

TEST_CASE("Sobol's first two dimensions and the bit reversal", "[render][light][sobol]") {
    CHECK(reverse_bits(1u) == 0x80000000u);
    CHECK(reverse_bits(0x12345678u) == 0x1e6a2c48u);
    CHECK(reverse_bits(reverse_bits(0xdeadbeefu)) == 0xdeadbeefu);
    // The second dimension in index order (Pascal's matrix mod 2, no Gray code): 0, 1/2, 3/4,
    // 1/4, 5/8, 1/8, 3/8, 7/8.
    const std::uint32_t want[8] = {0x00000000u, 0x80000000u, 0xc0000000u, 0x40000000u,
                                   0xa0000000u, 0x20000000u, 0x60000000u, 0xe0000000u};
    for (std::uint32_t i = 0; i < 8; ++i) CHECK(sobol_second(i) == want[i]);
}

TEST_CASE("every power-of-two prefix of a scrambled set is a (0, m, 2)-net",
          "[render][light][sobol]") {
    // Whatever the scramble: the points a second pass adds fill the strata the first left.
    for (std::uint32_t k = 0; k < 32; ++k) {
        const LightSeeds seeds{k * 0x9e3779b9u + 1u, k * 0x85ebca6bu + 7u};
        for (int m = 0; m <= 8; ++m) {
            INFO("seeds " << k << ", 2^" << m << " points");
            CHECK(is_net(seeds, m));
        }
    }
}

TEST_CASE("the scramble makes each point uniform over the light", "[render][light][sobol]") {
    // Point 0 over 4096 scrambles: mean 1/2, and a quarter of them in each quadrant (binomial
    // standard deviation 28 of 1024).
    double sum_s = 0.0, sum_t = 0.0;
    int quadrant[4] = {0, 0, 0, 0};
    for (std::uint32_t k = 0; k < 4096; ++k) {
        const std::uint64_t h = hash4(k, 1, 2, 3); // as the renderer seeds a point's set
        const LightPoint p = light_point(0, {std::uint32_t(h), std::uint32_t(h >> 32)});
        REQUIRE(p.s >= 0.0f);
        REQUIRE(p.s < 1.0f);
        REQUIRE(p.t >= 0.0f);
        REQUIRE(p.t < 1.0f);
        sum_s += p.s, sum_t += p.t;
        ++quadrant[(p.s >= 0.5f) + 2 * (p.t >= 0.5f)];
    }
    CHECK(sum_s / 4096 == Approx(0.5).margin(0.015));
    CHECK(sum_t / 4096 == Approx(0.5).margin(0.015));
    for (int q = 0; q < 4; ++q) CHECK(std::abs(quadrant[q] - 1024) < 120);
    // Two scrambles give two different sets.
    const LightPoint a = light_point(5, {1, 2}), b = light_point(5, {3, 4});
    CHECK((a.s != b.s || a.t != b.t));
}

TEST_CASE("the packet points are the scalar ones, bit for bit", "[render][light][sobol]") {
    const LightSeeds seeds[] = {{0, 0}, {1, 0xffffffffu}, {0x1234567u, 0x89abcdefu}};
    for (const LightSeeds& s : seeds)
        // Every start a packet may have, up to the last point (its tail past the set's end is
        // read too, and masked off by the caller).
        for (std::uint32_t first = 0; first < kMaxLightPoints; first += 3) {
            const LightPoints<W> p = light_points<W>(first, s);
            float ps[W], pt[W];
            p.s.store_unaligned(ps), p.t.store_unaligned(pt);
            for (int i = 0; i < W; ++i) {
                const LightPoint q = light_point(first + std::uint32_t(i), s);
                REQUIRE(std::memcmp(&ps[i], &q.s, sizeof(float)) == 0);
                REQUIRE(std::memcmp(&pt[i], &q.t, sizeof(float)) == 0);
            }
        }
}
