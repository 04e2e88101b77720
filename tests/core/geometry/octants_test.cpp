// OctantBins (core/geometry/octants.h): only the rays of packets that mix octants are regrouped,
// each exactly once, into octant groups padded to whole packets; the coherent packets are left in
// place. And the whole-stream kernels that use it against the single-ray kernel.

#include <cmath>
#include <set>
#include <vector>

#include "core/geometry/geometry.h"
#include "core/geometry/octants.h"
#include "tests/support/random_geometry.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

int octant_of(const Ray& r) {
    return int(std::signbit(r.dir.x)) | int(std::signbit(r.dir.y)) << 1 |
           int(std::signbit(r.dir.z)) << 2;
}

/// Packets of W rays: 0 coherent (+++), 1 mixed (x sign alternating, with a -0), 2 coherent
/// (-+-), 3 mixed in all three components, then a partial packet of 5 mixed rays.
RayStream mixed_stream() {
    RayStream s;
    for (int l = 0; l < W; ++l) s.push({{0, 0, 0}, {1, 0.5f, 0.25f}, 0, kInf});
    for (int l = 0; l < W; ++l) s.push({{0, 0, 0}, {l % 2 ? -0.0f : 1.0f, 1, 1}, 0, kInf});
    for (int l = 0; l < W; ++l) s.push({{0, 0, 0}, {-1, 0.5f, -0.25f}, 0, kInf});
    for (int l = 0; l < W; ++l)
        s.push({{0, 0, 0},
                {l & 1 ? -1.0f : 1.0f, l & 2 ? -1.0f : 1.0f, l & 4 ? -1.0f : 1.0f},
                0,
                kInf});
    for (int l = 0; l < 5; ++l) s.push({{0, 0, 0}, {1, l % 2 ? -1.0f : 1.0f, 1}, 0, kInf});
    return s;
}

} // namespace

TEST_CASE("octant bins regroup only the packets that mix octants", "[geometry][traversal]") {
    const RayStream s = mixed_stream();
    OctantBins bins;
    REQUIRE(bins.bin(s));
    REQUIRE(bins.mixed.size() == 5);
    CHECK(bins.mixed == std::vector<std::uint8_t>{0, 1, 0, 1, 1});
    // Every ray of the mixed packets once, none of the others; padding rays trace nothing.
    std::multiset<std::uint32_t> seen;
    REQUIRE(bins.source.size() == bins.rays.size());
    CHECK(bins.rays.size() % W == 0);
    for (std::size_t j = 0; j < bins.source.size(); ++j) {
        if (bins.source[j] == ~0u) {
            CHECK(std::isnan(bins.rays.ray(j).org.x));
            continue;
        }
        seen.insert(bins.source[j]);
        const Ray a = bins.rays.ray(j), b = s.ray(bins.source[j]);
        CHECK(a.dir.x == b.dir.x);
        CHECK(std::signbit(a.dir.x) == std::signbit(b.dir.x));
        CHECK(a.org.x == b.org.x);
    }
    std::multiset<std::uint32_t> want;
    for (std::uint32_t i = W; i < 2 * W; ++i) want.insert(i);
    for (std::uint32_t i = 3 * W; i < 4 * W + 5; ++i) want.insert(i);
    CHECK(seen == want);
    // Each binned packet holds one octant (padding aside), in stream order within it.
    for (std::size_t i = 0; i < bins.rays.size(); i += W) {
        int octant = -1;
        std::uint32_t last = 0;
        for (std::size_t l = 0; l < std::size_t(W); ++l) {
            const std::uint32_t from = bins.source[i + l];
            if (from == ~0u) continue;
            const int o = octant_of(s.ray(from));
            if (octant < 0) octant = o;
            CHECK(o == octant);
            CHECK(from >= last);
            last = from;
        }
    }
}

TEST_CASE("octant bins leave a stream of coherent packets alone", "[geometry][traversal]") {
    RayStream s;
    // Two octants, but never within one packet: nothing to bin.
    for (int l = 0; l < W; ++l) s.push({{0, 0, 0}, {1, 1, 1}, 0, kInf});
    for (int l = 0; l < W; ++l) s.push({{0, 0, 0}, {-1, 1, 1}, 0, kInf});
    for (int l = 0; l < 3; ++l) s.push({{0, 0, 0}, {1, -1, 1}, 0, kInf});
    OctantBins bins;
    CHECK_FALSE(bins.bin(s));
    CHECK_FALSE(bins.bin(RayStream{}));
}

TEST_CASE("whole-stream kernels on a stream of coherent and mixed packets equal single rays",
          "[geometry][traversal]") {
    const Geometry g = Geometry::build(pips::test::random_scene(5, 200, 4));
    // Rays from one point over the sphere of directions in a raster order, rows of 256: most
    // packets share an octant, the few on a sign change (four a row at most) do not.
    RayStream s;
    for (int y = 0; y < 33; ++y)
        for (int x = 0; x < 256; ++x) {
            const float th = 3.14159f * (float(y) + 0.5f) / 33.0f;
            const float ph = 6.28318f * (float(x) + 5.5f) / 256.0f; // changes mid-packet
            s.push({{0.1f, -0.2f, 0.05f},
                    {std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)},
                    0.0f,
                    kInf});
        }
    OctantBins bins;
    REQUIRE(bins.bin(s));
    int mixed = 0;
    for (const std::uint8_t m : bins.mixed) mixed += m;
    CHECK(mixed > 0);
    CHECK(mixed < int(bins.mixed.size()) / 2);
    HitStream hits;
    std::vector<std::uint8_t> occ;
    g.intersect(s, hits);
    g.occluded(s, occ);
    int wrong = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Hit one = g.intersect1(s.ray(i));
        if (hits.prim[i] != one.prim || (one.prim >= 0 && hits.t[i] != one.t)) ++wrong;
        if (occ[i] != (one.prim >= 0 ? 1 : 0)) ++wrong;
    }
    CHECK(wrong == 0);
}
