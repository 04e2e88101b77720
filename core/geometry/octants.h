#pragma once
// Rays grouped by the octant of their direction: whether a packet's rays share one (the packet
// kernels need it), and a stream regrouped so that its packets do.

#include <array>
#include <cstdint>
#include <vector>

#include "core/geometry/ray_stream.h"
#include "simd/simd.h"

namespace pips {

/// Per axis, the lanes of `live` whose direction component is negative: the sign bit, as safe_rcp
/// keeps it, so -0 counts as negative. A lane's octant is its three bits.
template <int K>
std::array<std::uint32_t, 3> negative_lanes(const Vec3v<K>& dir, std::uint32_t live) {
    std::array<std::uint32_t, 3> neg;
    for (int k = 0; k < 3; ++k)
        neg[std::size_t(k)] = movemask(copysign(vfloat<K>(1.0f), dir[k]) < vfloat<K>(0.0f)) & live;
    return neg;
}

/// Whether the lanes of `live` share one octant, given their negative_lanes.
inline bool one_octant(const std::array<std::uint32_t, 3>& neg, std::uint32_t live) {
    for (const std::uint32_t n : neg)
        if (n != 0 && n != live) return false;
    return true;
}

/// Whether the active rays share one octant of directions. Packets that do not (incoherent rays,
/// random bounces) lose to single rays in the packet kernel, which visits the union of the
/// lanes' paths: the kernels trace those one ray at a time (measured: docs/bvh.md).
template <int K>
bool coherent(const RayK<K>& rays, const vbool<K>& active) {
    const std::uint32_t live = movemask(active);
    return one_octant(negative_lanes<K>(rays.dir, live), live);
}

/// The rays of a stream's packets (W rays each) that mix octants, regrouped by the octant of
/// their direction, so that they too are traced as coherent packets instead of one ray at a time:
/// each octant's rays in their stream order, each group padded to whole packets of W with rays
/// that trace nothing (NaN origin). The coherent packets stay where they are and are traced in
/// place: copying every ray of a stream into octant groups and its hits back cost 4-5% of a
/// camera stream's trace where only the packets on the image's centre lines mix octants.
struct OctantBins {
    RayStream rays;                    ///< the mixed packets' rays, grouped by octant
    std::vector<std::uint32_t> source; ///< per binned ray, its index in the stream; ~0u: padding
    std::vector<std::uint8_t> mixed;   ///< per packet of the stream: 1 where its rays are binned

    /// False (and nothing binned) when every packet of the stream is coherent.
    bool bin(const RayStream& in);
};

} // namespace pips
