#pragma once
// Whitted shading of a batch of camera rays as waves: every wave's rays (camera, then mirror and
// refraction bounces) are one RayStream traced in packets, and the shadow rays of a wave are one
// more, traced with the any-hit packet kernel. For opaque materials the same terms as
// whitted_shade_hit, summed in another order (each path's weight times its local term), so the
// colours agree to rounding.

#include <cstdint>

#include "core/geometry/ray_stream.h"
#include "core/world.h"

namespace pips {

struct WaveCounters {
    std::uint64_t shadow = 0;
    std::uint64_t reflection = 0;
    std::uint64_t refraction = 0;
};

struct WaveSettings {
    int max_depth = 8;            ///< bounces (reflection or refraction) after the camera ray
    float cutoff = 1.0f / 256.0f; ///< no secondary ray whose weight is below this in every channel
};

/// Shades the rays of `camera` (n = camera.size()) into out[0 .. n). A hit's colour is its
/// emission, plus (1 - transparency) times its ambient and lit Phong terms, plus the mirror ray
/// weighted by the mirror weight (the specular colour unless set), plus the refracted ray
/// weighted by the transparency (Snell's law with the material's index inside, 1 outside; on
/// total internal reflection the refracted weight goes to the mirror ray). No Fresnel term, as
/// in the seed tracer. Shadow rays pass transparent surfaces attenuated by their transparency
/// and tinted by their diffuse colour (so a red glass die casts a red shadow); in scenes with
/// no transparent material they are traced with the any-hit kernel.
void shade_waves(const World& world, const RayStream& camera, const WaveSettings& settings,
                 Vec3* out, WaveCounters& counters);

} // namespace pips
