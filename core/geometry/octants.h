#pragma once
// Rays grouped by the octant of their direction: whether a packet's rays share one (the packet
// kernels need it), and a stream regrouped so that its packets do.

#include <cstdint>
#include <vector>

#include "core/geometry/ray_stream.h"
#include "simd/simd.h"

namespace pips {

/// Whether the active rays share one octant of directions. Packets that do not (incoherent rays,
/// random bounces) lose to single rays in the packet kernel, which visits the union of the
/// lanes' paths: the kernels trace those one ray at a time (measured: docs/bvh.md).
template <int K>
bool coherent(const RayK<K>& rays, const vbool<K>& active) {
    const std::uint32_t live = movemask(active);
    const int lead = std::countr_zero(live);
    for (int k = 0; k < 3; ++k) {
        // The sign bit, as safe_rcp keeps it: -0 counts as negative.
        const std::uint32_t neg =
            movemask(copysign(vfloat<K>(1.0f), rays.dir[k]) < vfloat<K>(0.0f)) & live;
        if (neg != ((neg >> lead) & 1u ? live : 0u)) return false;
    }
    return true;
}

/// A stream's rays regrouped by the octant of their direction, so that packets that would mix
/// octants (and fall back to single rays) are coherent: each octant's rays in their own order,
/// each group padded to whole packets of W with rays that trace nothing (NaN origin).
struct OctantBins {
    RayStream rays;
    std::vector<std::uint32_t> source; ///< per binned ray, its index in the stream; ~0u: padding

    /// False (and nothing binned) when the stream's rays all share one octant.
    bool bin(const RayStream& in);
};

} // namespace pips
