// simd/vec3v.h: packet vector algebra equals the scalar Vec3 lane by lane, bit for bit.

#include <algorithm>

#include "simd/memory.h"
#include "simd/vec3v.h"
#include "tests/support/float_cases.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;
using pips::test::same_float;

namespace {

template <int K>
Vec3v<K> load_vec(const std::vector<float>& v, std::size_t i) {
    return {load_unaligned<K>(&v[i]), load_unaligned<K>(&v[i + K]),
            load_unaligned<K>(&v[i + 2 * K])};
}
Vec3 scalar_vec(const std::vector<float>& v, std::size_t i, int K, int l) {
    return {v[i + l], v[i + K + l], v[i + 2 * K + l]};
}
bool same_vec(const Vec3& a, const Vec3& b) {
    return same_float(a.x, b.x) && same_float(a.y, b.y) && same_float(a.z, b.z);
}

} // namespace

TEMPLATE_LIST_TEST_CASE("Vec3v operations equal scalar Vec3 per lane", "[simd][vec3v]",
                        PacketWidths) {
    constexpr int K = TestType::value;
    // Moderate magnitudes plus the specials: products must not all overflow.
    auto a = pips::test::special_floats();
    const auto r = pips::test::random_floats(16 * 3 * 40, 31, -20, 20);
    a.insert(a.end(), r.begin(), r.end());
    auto b = a;
    std::rotate(b.begin(), b.begin() + 3, b.end());
    for (std::size_t i = 0; i + 3 * K <= a.size(); i += 3 * K) {
        const auto pa = load_vec<K>(a, i), pb = load_vec<K>(b, i);
        const auto sum = pa + pb, diff = pa - pb, prod = pa * pb, scaled = pa * pb.x;
        const auto c = cross(pa, pb), n = normalize(pa), lo = min(pa, pb), hi = max(pa, pb);
        const auto d = dot(pa, pb), len = length(pa);
        const auto pick = select(pa.x < pb.x, pa, pb);
        for (int l = 0; l < K; ++l) {
            const Vec3 sa = scalar_vec(a, i, K, l), sb = scalar_vec(b, i, K, l);
            CHECK(same_vec(lane(sum, l), sa + sb));
            CHECK(same_vec(lane(diff, l), sa - sb));
            CHECK(same_vec(lane(prod, l), sa * sb));
            CHECK(same_vec(lane(scaled, l), sa * sb.x));
            CHECK(same_vec(lane(c, l), cross(sa, sb)));
            CHECK(same_vec(lane(n, l), normalize(sa)));
            CHECK(same_vec(lane(lo, l), min(sa, sb)));
            CHECK(same_vec(lane(hi, l), max(sa, sb)));
            CHECK(same_float(lane(d, l), dot(sa, sb)));
            CHECK(same_float(lane(len, l), length(sa)));
            CHECK(same_vec(lane(pick, l), select(sa.x < sb.x, sa, sb)));
        }
    }
}

TEST_CASE("Vec3 algebra has the expected values", "[simd][vec3v]") {
    const Vec3 x{1, 0, 0}, y{0, 1, 0};
    CHECK(same_vec(cross(x, y), Vec3{0, 0, 1}));
    CHECK(dot(Vec3{1, 2, 3}, Vec3{4, -5, 6}) == 12.0f);
    CHECK(length(Vec3{3, 4, 12}) == 13.0f);
    const Vec3v<W> broadcast(Vec3{1, 2, 3});
    CHECK(same_vec(lane(broadcast, W - 1), Vec3{1, 2, 3}));
    Vec3 v{1, 2, 3};
    CHECK(v[0] == 1.0f);
    CHECK(v[2] == 3.0f);
}
