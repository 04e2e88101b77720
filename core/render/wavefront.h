#pragma once
// Whitted shading of a batch of camera rays as waves: every wave's rays (camera, then mirror
// bounces) are one RayStream traced in packets, and the shadow rays of a wave are one more,
// traced with the any-hit packet kernel. The same terms as whitted_shade_hit, summed in another
// order (each path's weight times its local term), so the colours agree to rounding.

#include <cstdint>

#include "core/geometry/ray_stream.h"
#include "core/world.h"

namespace pips {

struct WaveCounters {
    std::uint64_t shadow = 0;
    std::uint64_t reflection = 0;
};

/// Shades the rays of `camera` (n = camera.size()) into out[0 .. n): what each sees with
/// max_depth mirror bounces.
void shade_waves(const World& world, const RayStream& camera, int max_depth, Vec3* out,
                 WaveCounters& counters);

} // namespace pips
