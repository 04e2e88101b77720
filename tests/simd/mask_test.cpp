// simd/mask.h: select, any/all/none, movemask and counts against per-lane scalar logic.

#include <algorithm>
#include <random>

#include "simd/mask.h"
#include "simd/memory.h"
#include "tests/support/float_cases.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;

namespace {

/// A K-lane mask from the bits of `bits` (lane i set where bit i is).
template <int K>
vbool<K> mask_from_bits(std::uint32_t bits) {
    alignas(64) float values[16];
    for (int l = 0; l < 16; ++l) values[l] = ((bits >> l) & 1u) ? 1.0f : 0.0f;
    return load<K>(values) == vfloat<K>(1.0f);
}

} // namespace

TEMPLATE_LIST_TEST_CASE("movemask, any, all, none and count follow the lanes", "[simd][mask]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    const std::uint32_t full = (1u << K) - 1u;
    std::mt19937 rng(11);
    std::vector<std::uint32_t> patterns = {
        0u, full, 1u, 1u << (K - 1), 0x5555u & full, 0xAAAAu & full};
    for (int i = 0; i < 200; ++i) patterns.push_back(rng() & full);
    for (std::uint32_t bits : patterns) {
        const auto m = mask_from_bits<K>(bits);
        INFO("bits " << bits);
        CHECK(movemask(m) == bits);
        CHECK(any(m) == (bits != 0));
        CHECK(all(m) == (bits == full));
        CHECK(none(m) == (bits == 0));
        CHECK(count(m) == std::popcount(bits));
        for (int l = 0; l < K; ++l) CHECK(lane(m, l) == bool((bits >> l) & 1u));
        CHECK(movemask(lane_mask<K>(bits)) == bits);
        for (int l = 0; l < K; ++l) CHECK(lane(lane_mask<K>(bits), l) == bool((bits >> l) & 1u));
    }
}

TEMPLATE_LIST_TEST_CASE("select picks lanes for floats, ints and masks", "[simd][mask]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    const auto a = pips::test::float_cases(16 * 8, 12);
    std::mt19937 rng(13);
    for (std::size_t i = 0; i + 2 * K <= a.size(); i += K) {
        const std::uint32_t bits = rng() & ((1u << K) - 1u);
        const auto m = mask_from_bits<K>(bits);
        const auto x = load_unaligned<K>(&a[i]);
        const auto y = load_unaligned<K>(&a[i + K]);
        const auto f = select(m, x, y);
        const auto n = select(m, lane_index<K>(), vint<K>(-1));
        const auto b = select(m, x < y, x >= y);
        for (int l = 0; l < K; ++l) {
            const bool on = (bits >> l) & 1u;
            CHECK(pips::test::same_float(lane(f, l), on ? a[i + l] : a[i + K + l]));
            CHECK(lane(n, l) == (on ? l : -1));
            CHECK(lane(b, l) == (on ? (a[i + l] < a[i + K + l]) : (a[i + l] >= a[i + K + l])));
        }
    }
    CHECK(select(true, 1.0f, 2.0f) == 1.0f);
    CHECK(select(false, 1, 2) == 2);
}

TEMPLATE_LIST_TEST_CASE("first_lanes and lane_index describe partial packets", "[simd][mask]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    for (int n = -1; n <= K + 1; ++n) {
        const int clamped = std::clamp(n, 0, K);
        CHECK(movemask(first_lanes<K>(n)) == (clamped == 32 ? ~0u : (1u << clamped) - 1u));
    }
    for (int l = 0; l < K; ++l) CHECK(lane(lane_index<K>(), l) == l);
    CHECK(first_lanes<1>(1));
    CHECK_FALSE(first_lanes<1>(0));
}

TEST_CASE("xsimd 8.1's AVX-512 mask ^ is an OR: kernels must not use ^ on masks", "[simd][mask]") {
    // xsimd 8.1's avx512f bitwise_xor for batch_bool returns self.data | other.data. Pinned here
    // so the day it is fixed this test says so; kernels write (a & !b) | (b & !a) instead.
    const std::uint32_t a = 0x0101u, b = 0x0107u;
    const auto x8 = lane_mask<8>(a & 0xffu) ^ lane_mask<8>(b & 0xffu);
    CHECK(movemask(x8) == ((a ^ b) & 0xffu)); // AVX2: a true exclusive or
    const auto safe8 = (lane_mask<8>(a) & !lane_mask<8>(b)) | (lane_mask<8>(b) & !lane_mask<8>(a));
    CHECK(movemask(safe8) == ((a ^ b) & 0xffu));
#if defined(__AVX512F__)
    const auto x16 = lane_mask<16>(a) ^ lane_mask<16>(b);
    CHECK(movemask(x16) == (a | b)); // the bug: an OR
    const auto safe16 =
        (lane_mask<16>(a) & !lane_mask<16>(b)) | (lane_mask<16>(b) & !lane_mask<16>(a));
    CHECK(movemask(safe16) == (a ^ b));
#endif
}
