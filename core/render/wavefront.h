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

class RayLog;

struct WaveCounters {
    std::uint64_t shadow = 0;
    std::uint64_t reflection = 0;
    std::uint64_t refraction = 0;
};

/// How area lights choose their shadow rays (WaveSettings::shadow_rule).
enum class ShadowRule : std::uint8_t {
    seed,    ///< jittered n x n grid, a finer grid where it disagrees (the seed tracer's)
    corners, ///< the light's corners decide; a scrambled Sobol set where they disagree
};

struct WaveSettings {
    int max_depth = 8;            ///< bounces (reflection or refraction) after the camera ray
    float cutoff = 1.0f / 256.0f; ///< no secondary ray whose weight is below this in every channel
    /// Area lights. The seed's rule (shadow_rule seed, with 9 and 2 as the seed tracer had
    /// them): shadow rays to jittered points of an n x n grid over the light (n * n =
    /// shadow_samples, a square); where they disagree (penumbra), refine^2 times as many more on
    /// a grid refine times as fine. 9 and 2: 9 rays in full light or shadow, 9 + 36 = 45 in the
    /// penumbra; refine 1 turns the refinement off. The corners rule (the default): rays to the
    /// light's 4 corners and to the first shadow_samples / refine^2 points of a scrambled Sobol
    /// set; where all bring the same light the point is fully lit (its terms averaged over
    /// shadow_samples points with no rays) or dark, else it gets shadow_samples Sobol rays in
    /// all. 64 and 4: 8 rays in full light or shadow, 68 in the penumbra; refine 1: 64 Sobol
    /// rays everywhere. Points seen at a path weight below 1/4 in every channel (deep in
    /// reflections and refractions) send one ray under either rule.
    int shadow_samples = 64;
    int shadow_refine = 4;
    ShadowRule shadow_rule = ShadowRule::corners;
    /// Split a transparent surface's weight between the refracted and the mirror ray by
    /// Schlick's Fresnel term; off (the seed's look): all of it refracts, barring total internal
    /// reflection.
    bool schlick = false;
    /// Texture filtering: each camera ray stands for a cone whose width grows by this much per
    /// unit of distance (radians: the angle a sample's share of the image subtends); texture
    /// lookups blend the mip levels that width covers. 0: the finest level, unfiltered.
    /// Reflected and refracted rays carry the cone on from where they start.
    float cone_spread = 0.0f;
    /// Where to record every stream traced (camera, shadow, bounce rays), for benchmarks that
    /// replay them; null: nothing recorded.
    RayLog* log = nullptr;
};

/// Shades the rays of `camera` (n = camera.size()) into out[0 .. n). A hit's colour is its
/// emission, plus (1 - transparency) times its ambient and lit Phong terms, plus the mirror ray
/// weighted by the mirror weight (the specular colour unless set), plus the refracted ray
/// weighted by the transparency and filtered by the diffuse colour scaled to a largest channel of
/// 1 (Snell's law with the material's index inside, 1 outside; on total internal reflection the
/// refracted weight goes to the mirror ray). No Fresnel term unless asked (schlick), as in the
/// seed tracer. Shadow rays pass transparent surfaces attenuated and filtered the same way (so a
/// red plastic die casts a red shadow and shows red through); in scenes with no transparent
/// material they are traced with the any-hit kernel.
///
/// With `aim`, per camera ray the direction through the centre of the region of the image it
/// stands for: the first hit's texture lookups are taken there, on the hit's tangent plane
/// (filtered textures only: cone_spread above 0).
///
/// With `plain`, per camera ray the factor per channel that takes its first hit's diffuse
/// colour to what it would be with the diffuse map at its mean (clamped to [1/8, 8]); 1 where
/// the first hit has no diffuse map or there is none (what the sampler's error rule compares:
/// Shaded::plain).
void shade_waves(const World& world, const RayStream& camera, const WaveSettings& settings,
                 Vec3* out, WaveCounters& counters, const Vec3* aim = nullptr,
                 Vec3* plain = nullptr);

} // namespace pips
