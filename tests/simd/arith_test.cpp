// simd/arith.h: every packet operation against its scalar twin, lane by lane, on specials
// (inf, NaN, denormals, -0) paired with each other and with random floats of every magnitude.

#include <algorithm>
#include <cmath>
#include <limits>

#include "simd/arith.h"
#include "simd/memory.h"
#include "tests/support/float_cases.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;
using pips::test::same_float;

namespace {

/// Runs op_packet on K-lane slices and op_scalar per lane; checks bitwise equality (NaN == NaN).
template <int K, class PacketOp, class ScalarOp>
void check_unary(const std::vector<float>& a, PacketOp op_packet, ScalarOp op_scalar) {
    for (std::size_t i = 0; i + K <= a.size(); i += K) {
        const vfloat<K> r = op_packet(load_unaligned<K>(&a[i]));
        for (int l = 0; l < K; ++l) {
            const float expected = op_scalar(a[i + l]);
            INFO("input " << a[i + l] << " lane " << l);
            CHECK(same_float(lane(r, l), expected));
        }
    }
}

template <int K, class PacketOp, class ScalarOp>
void check_binary(const std::vector<float>& a, PacketOp op_packet, ScalarOp op_scalar) {
    const std::size_t n_special = pips::test::special_floats().size();
    // Pair every special with every special (rotations of b), then the random tail with itself.
    for (std::size_t shift = 0; shift < n_special; ++shift) {
        std::vector<float> b = a;
        std::rotate(b.begin(), b.begin() + long(shift), b.end());
        for (std::size_t i = 0; i + K <= a.size(); i += K) {
            const vfloat<K> r = op_packet(load_unaligned<K>(&a[i]), load_unaligned<K>(&b[i]));
            for (int l = 0; l < K; ++l) {
                const float expected = op_scalar(a[i + l], b[i + l]);
                if (!same_float(lane(r, l), expected)) {
                    INFO("a = " << a[i + l] << ", b = " << b[i + l] << ", packet " << lane(r, l)
                                << ", scalar " << expected);
                    CHECK(false);
                }
            }
        }
    }
}

} // namespace

TEMPLATE_LIST_TEST_CASE("min and max match the scalar rule a < b ? a : b, NaN included",
                        "[simd][arith]", PacketWidths) {
    constexpr int K = TestType::value;
    const auto a = pips::test::float_cases(16 * 16, 1);
    check_binary<K>(
        a, [](auto x, auto y) { return pips::min(x, y); },
        [](float x, float y) { return x < y ? x : y; });
    check_binary<K>(
        a, [](auto x, auto y) { return pips::max(x, y); },
        [](float x, float y) { return x > y ? x : y; });
}

TEST_CASE("min and max return the second operand when either is NaN", "[simd][arith]") {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    CHECK(pips::min(nan, 1.0f) == 1.0f);
    CHECK(std::isnan(pips::min(1.0f, nan)));
    CHECK(pips::max(nan, -1.0f) == -1.0f);
    CHECK(std::isnan(pips::max(-1.0f, nan)));
    const vfloat<W> r = pips::min(vfloat<W>(nan), vfloat<W>(2.0f));
    CHECK(lane(r, W - 1) == 2.0f);
    CHECK(std::isnan(lane(pips::min(vfloat<W>(2.0f), vfloat<W>(nan)), 0)));
}

TEMPLATE_LIST_TEST_CASE("fma is fused in packets exactly as std::fma", "[simd][arith]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    const auto a = pips::test::float_cases(16 * 16, 2);
    auto c = a;
    std::rotate(c.begin(), c.begin() + 5, c.end());
    for (std::size_t shift = 0; shift < 40; ++shift) {
        auto b = a;
        std::rotate(b.begin(), b.begin() + long(shift), b.end());
        for (std::size_t i = 0; i + K <= a.size(); i += K) {
            const auto r = pips::fma(load_unaligned<K>(&a[i]), load_unaligned<K>(&b[i]),
                                     load_unaligned<K>(&c[i]));
            for (int l = 0; l < K; ++l) {
                const float expected = std::fma(a[i + l], b[i + l], c[i + l]);
                if (!same_float(lane(r, l), expected)) {
                    INFO(a[i + l] << " * " << b[i + l] << " + " << c[i + l]);
                    CHECK(false);
                }
            }
        }
    }
    // The case that tells fused from unfused: (1 + 2^-12)^2 - (1 + 2^-11) = 2^-24 exactly.
    const float x = 1.0f + std::ldexp(1.0f, -12);
    const float y = -(1.0f + std::ldexp(1.0f, -11));
    CHECK(lane(pips::fma(vfloat<K>(x), vfloat<K>(x), vfloat<K>(y)), 0) == std::ldexp(1.0f, -24));
}

TEMPLATE_LIST_TEST_CASE("abs, sqrt, copysign, is_nan and is_finite match scalar code",
                        "[simd][arith]", PacketWidths) {
    constexpr int K = TestType::value;
    const auto a = pips::test::float_cases(16 * 32, 3);
    check_unary<K>(
        a, [](auto x) { return pips::abs(x); }, [](float x) { return std::fabs(x); });
    check_unary<K>(
        a, [](auto x) { return pips::sqrt(x); }, [](float x) { return std::sqrt(x); });
    check_binary<K>(
        a, [](auto x, auto y) { return pips::copysign(x, y); },
        [](float x, float y) { return std::copysign(x, y); });
    for (std::size_t i = 0; i + K <= a.size(); i += K) {
        const auto v = load_unaligned<K>(&a[i]);
        for (int l = 0; l < K; ++l) {
            CHECK(lane(is_nan(v), l) == std::isnan(a[i + l]));
            CHECK(lane(is_finite(v), l) == std::isfinite(a[i + l]));
        }
    }
}

TEMPLATE_LIST_TEST_CASE("xsimd's packet != is ordered: NaN != NaN is false, unlike scalar C++",
                        "[simd][arith]", PacketWidths) {
    // Pinned so that an xsimd upgrade that changes it is noticed: kernels use is_nan instead.
    constexpr int K = TestType::value;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const vfloat<K> v(nan);
    CHECK(none(v != v));
    CHECK(all(is_nan(v)));
    volatile float s = nan;
    CHECK(s != s);
}

TEMPLATE_LIST_TEST_CASE("rcp is within 2 ulp of 1/x and exact on zeros, infinities and NaN",
                        "[simd][arith]", PacketWidths) {
    constexpr int K = TestType::value;
    const auto a = pips::test::float_cases(16 * 256, 4);
    for (std::size_t i = 0; i + K <= a.size(); i += K) {
        const auto r = rcp(load_unaligned<K>(&a[i]));
        for (int l = 0; l < K; ++l) {
            const float x = a[i + l];
            const float got = lane(r, l);
            const float exact = 1.0f / x;
            INFO("x = " << x << ": rcp " << got << ", 1/x " << exact);
            if (std::isnan(x) || x == 0.0f || std::isinf(x)) {
                CHECK(same_float(got, exact));
            } else if (std::fpclassify(x) == FP_SUBNORMAL ||
                       std::fabs(exact) < std::ldexp(1.0f, -125)) {
                // Denormal inputs, results at the edge of the range: the estimate may flush.
                const bool flushed = std::isinf(got) || got == 0.0f;
                CHECK((flushed || pips::test::ulp_distance(got, exact) <= 2));
                CHECK(std::signbit(got) == std::signbit(x));
            } else {
                CHECK(pips::test::ulp_distance(got, exact) <= 2);
            }
        }
    }
    CHECK(rcp(0.0f) == std::numeric_limits<float>::infinity());
    CHECK(lane(rcp(vfloat<K>(-0.0f)), 0) == -std::numeric_limits<float>::infinity());
    CHECK(same_float(lane(rcp(vfloat<K>(-kInf)), K - 1), -0.0f));
}

TEMPLATE_LIST_TEST_CASE("horizontal reductions agree with a scalar fold", "[simd][arith]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    const auto a = pips::test::float_cases(16 * 64, 5);
    for (std::size_t i = 0; i + K <= a.size(); i += K) {
        const auto v = load_unaligned<K>(&a[i]);
        float lo = kInf, hi = -kInf;
        double sum = 0.0, magnitude = 0.0;
        bool nan = false, pos_inf = false, neg_inf = false;
        for (int l = 0; l < K; ++l) {
            const float x = a[i + l];
            if (std::isnan(x)) {
                nan = true;
                continue;
            }
            lo = std::min(lo, x);
            hi = std::max(hi, x);
            pos_inf |= x == kInf;
            neg_inf |= x == -kInf;
            sum += x;
            magnitude += std::fabs(double(x));
        }
        CHECK(reduce_min(v) == lo);
        CHECK(reduce_max(v) == hi);
        const float s = reduce_add(v);
        if (nan || (pos_inf && neg_inf)) {
            CHECK(std::isnan(s));
        } else if (pos_inf || neg_inf) {
            CHECK(s == (pos_inf ? kInf : -kInf));
        } else if (std::isfinite(magnitude) && magnitude < 1e37) {
            // Lane order of the additions is the ISA's: bound the error by K roundings.
            CHECK(std::fabs(double(s) - sum) <= K * 6e-8 * magnitude + 1e-45);
        }
    }
    const float nan = std::numeric_limits<float>::quiet_NaN();
    CHECK(reduce_min(vfloat<K>(nan)) == kInf);
    CHECK(reduce_max(vfloat<K>(nan)) == -kInf);
    CHECK(reduce_add(vfloat<K>(1.5f)) == 1.5f * K);
}
