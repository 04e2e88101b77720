// simd/memory.h: loads, stores, gathers and bit casts against plain array code.

#include <algorithm>
#include <bit>
#include <random>

#include "simd/memory.h"
#include "tests/support/float_cases.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;
using pips::test::same_float;

TEMPLATE_LIST_TEST_CASE("load and store round-trip every bit pattern", "[simd][memory]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    const auto cases = pips::test::float_cases(16 * 8, 21);
    alignas(64) float in[64], out[64];
    for (std::size_t base = 0; base + 64 <= cases.size(); base += 64) {
        std::copy_n(cases.begin() + long(base), 64, in);
        for (int i = 0; i + K <= 64; i += K) store(out + i, load<K>(in + i));
        for (int i = 0; i < 64; ++i) CHECK(same_float(out[i], in[i]));
        // Unaligned: shifted by one float.
        for (int i = 1; i + K <= 64; i += K) store_unaligned(out + i, load_unaligned<K>(in + i));
        for (int i = 1; i + K <= 64; ++i) CHECK(same_float(out[i], in[i]));
    }
    alignas(64) std::int32_t ints[16], ints_out[16];
    for (int i = 0; i < 16; ++i) ints[i] = i * 7919 - 40000;
    store(ints_out, load<K>(ints));
    for (int i = 0; i < K; ++i) CHECK(ints_out[i] == ints[i]);
}

TEMPLATE_LIST_TEST_CASE("gather reads base[index] per lane and skips inactive lanes",
                        "[simd][memory]", PacketWidths) {
    constexpr int K = TestType::value;
    const auto table = pips::test::float_cases(1000, 22);
    std::mt19937 rng(23);
    std::uniform_int_distribution<std::int32_t> index(0, std::int32_t(table.size()) - 1);
    for (int round = 0; round < 100; ++round) {
        alignas(64) std::int32_t idx[16];
        for (auto& i : idx) i = index(rng);
        const std::uint32_t bits = rng() & ((1u << K) - 1u);
        alignas(64) float on[16];
        for (int l = 0; l < 16; ++l) on[l] = ((bits >> l) & 1u) ? 1.0f : 0.0f;
        const vbool<K> active = load<K>(on) == vfloat<K>(1.0f);
        // Inactive lanes get indices far outside the table: they must not be read.
        alignas(64) std::int32_t wild[16];
        for (int l = 0; l < 16; ++l) wild[l] = ((bits >> l) & 1u) ? idx[l] : 1 << 30;
        const auto all = gather(table.data(), load<K>(idx));
        const auto masked = gather(table.data(), load<K>(wild), active);
        for (int l = 0; l < K; ++l) {
            CHECK(same_float(lane(all, l), table[std::size_t(idx[l])]));
            const float expected = ((bits >> l) & 1u) ? table[std::size_t(idx[l])] : 0.0f;
            CHECK(same_float(lane(masked, l), expected));
            CHECK(same_float(gather(table.data(), wild[l], bool((bits >> l) & 1u)), expected));
        }
    }
}

TEMPLATE_LIST_TEST_CASE("bit casts and conversions match std::bit_cast and C casts",
                        "[simd][memory]", PacketWidths) {
    constexpr int K = TestType::value;
    const auto cases = pips::test::float_cases(16 * 16, 24);
    for (std::size_t i = 0; i + K <= cases.size(); i += K) {
        const auto v = load_unaligned<K>(&cases[i]);
        const auto bits = float_as_int(v);
        const auto back = int_as_float(bits);
        for (int l = 0; l < K; ++l) {
            CHECK(lane(bits, l) == std::bit_cast<std::int32_t>(cases[i + l]));
            CHECK(std::bit_cast<std::uint32_t>(lane(back, l)) ==
                  std::bit_cast<std::uint32_t>(cases[i + l]));
        }
    }
    // Conversions only where C defines them: |x| < 2^31.
    const auto in_range = pips::test::random_floats(16 * 16, 25, -10, 30);
    for (std::size_t i = 0; i + K <= in_range.size(); i += K) {
        const auto v = load_unaligned<K>(&in_range[i]);
        const auto n = to_int(v);
        const auto f = to_float(n);
        for (int l = 0; l < K; ++l) {
            CHECK(lane(n, l) == std::int32_t(in_range[i + l]));
            CHECK(lane(f, l) == float(std::int32_t(in_range[i + l])));
        }
    }
}
