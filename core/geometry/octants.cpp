#include "core/geometry/octants.h"

#include <bit>
#include <limits>

namespace pips {

namespace {

/// The octants of the packet at i's live lanes (negative_lanes), and whether they differ.
struct OctantBits {
    std::array<std::uint32_t, 3> neg;

    OctantBits(const RayStream& in, std::size_t i, std::uint32_t live)
        : neg(negative_lanes<W>({load<W>(&in.dx[i]), load<W>(&in.dy[i]), load<W>(&in.dz[i])},
                                live)) {}
    bool mixed(std::uint32_t live) const { return !one_octant(neg, live); }
    int octant(int l) const {
        return int(neg[0] >> l & 1u) | int(neg[1] >> l & 1u) << 1 | int(neg[2] >> l & 1u) << 2;
    }
};

} // namespace

bool OctantBins::bin(const RayStream& in) {
    const std::size_t n = in.size(), packets = (n + W - 1) / W;
    mixed.assign(packets, 0);
    std::size_t counts[8] = {};
    bool any = false;
    for (std::size_t p = 0; p < packets; ++p) {
        const std::uint32_t live = movemask(in.active<W>(p * W));
        const OctantBits bits(in, p * W, live);
        if (!bits.mixed(live)) continue;
        mixed[p] = 1, any = true;
        for (std::uint32_t m = live; m; m &= m - 1) ++counts[bits.octant(std::countr_zero(m))];
    }
    if (!any) return false;
    std::size_t start[8];
    std::size_t total = 0;
    for (int o = 0; o < 8; ++o) {
        start[o] = total;
        total += (counts[o] + W - 1) / W * W;
    }
    source.assign(total, ~0u);
    for (std::size_t p = 0; p < packets; ++p) {
        if (!mixed[p]) continue;
        const std::uint32_t live = movemask(in.active<W>(p * W));
        const OctantBits bits(in, p * W, live);
        for (std::uint32_t m = live; m; m &= m - 1) {
            const int l = std::countr_zero(m);
            source[start[bits.octant(l)]++] = std::uint32_t(p * W + std::size_t(l));
        }
    }
    rays.clear();
    rays.reserve(total);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (const std::uint32_t i : source)
        rays.push(i == ~0u ? Ray{{nan, nan, nan}, {1, 1, 1}, 0.0f, 0.0f} : in.ray(i));
    return true;
}

} // namespace pips
