#pragma once
// The renderer: the adaptive sampler's batches of sample positions become streams of camera
// rays traced in packets of W through the BVH, shaded in waves (Whitted: point lights, hard
// shadows, mirrors, refraction) whose shadow and secondary rays are traced as packet streams.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/image/image.h"
#include "core/render/adaptive.h"
#include "core/render/wavefront.h"
#include "core/world.h"

namespace pips {

class RayLog;

/// Shades some of render's batches somewhere else (other MPI ranks: core/mpi/batch_farm.h): the
/// sampler's RemoteShade (offer, drain), and the secondary rays the batches it took traced,
/// which render adds to its report after the last level.
struct Offload {
    RemoteShade remote;
    std::function<WaveCounters()> counters;
};

struct RenderSettings {
    AdaptiveSettings sampling;    ///< image size, samples per pixel, thresholds, seed
    int max_depth = 8;            ///< bounces (mirror or refraction) after the camera ray
    float cutoff = 1.0f / 256.0f; ///< no secondary ray whose weight is below this everywhere
    int shadow_samples = 64;      ///< area lights: shadow rays per point (WaveSettings)
    int shadow_refine = 4;        ///< area lights: penumbra refinement; 1 turns it off
    bool schlick = false;         ///< Schlick's Fresnel term on transparent surfaces (WaveSettings)
    /// How area lights spend the two above (WaveSettings); the seed's rule had 9 and 2.
    ShadowRule shadow_rule = ShadowRule::corners;
    /// Filter texture lookups over each sample's share of the image (mip levels by ray cones);
    /// off: every lookup reads the finest level (point-sampled textures, aliasing left to the
    /// sampler).
    bool filter_textures = true;
    /// Extra channels: "spp" (samples per pixel), and from each pixel's centre ray "depth",
    /// "normal", "albedo" (the material's diffuse colour), "cost" (BVH node visits plus
    /// primitive tests).
    std::vector<std::string> aovs;
    /// Records the streams the render traces (WaveSettings::log); null: none.
    RayLog* ray_log = nullptr;
    /// Offered every batch first; null: every batch is shaded here.
    const Offload* offload = nullptr;
};

inline constexpr int kSppBins = 6; ///< 1, 4, 16, 64, 256, 1024 samples per pixel

struct RenderReport {
    std::uint64_t camera_rays = 0;
    std::uint64_t shadow_rays = 0;
    std::uint64_t reflection_rays = 0;
    std::uint64_t refraction_rays = 0;
    std::uint64_t samples = 0;
    double mean_spp = 0.0;
    std::uint32_t max_spp = 0;
    /// Pixels by samples: bin k counts those with more than 4^(k-1) and at most 4^k samples
    /// (bin 0: exactly 1), k = 0 .. kSppBins - 1.
    std::vector<std::uint64_t> spp_histogram;
    int levels = 0;
    double seconds = 0.0;
    /// Time this process's threads spent shading batches (summed over threads; the rest of
    /// `seconds` x threads is the sampler's own work and idle time).
    double shading_seconds = 0.0;
    std::uint64_t batches = 0; ///< batches this process shaded (not those offloaded)
};

/// The AOV names render accepts.
const std::vector<std::string>& render_aov_names();

/// Adds the AOVs traced from each pixel's centre ray to `image` (its size gives the rays), in
/// this order: "depth", "normal.X/Y/Z", "albedo.R/G/B", "cost" (see RenderSettings::aovs).
/// Where the centre ray hits nothing, depth, normal and albedo are 0 (every value finite).
void add_centre_aovs(const World& world, Image& image, bool depth, bool normal, bool albedo,
                     bool cost);

/// Shades one batch of the adaptive sampler's samples as render does (camera rays from the
/// positions, then shade_waves), so that a batch shaded by another process has the same colours,
/// bit for bit. Image size, depth, cutoff, shadow and texture settings come from `settings`.
void shade_batch(const World& world, const RenderSettings& settings, const float* x, const float* y,
                 std::size_t n, float cell, Shaded* out, WaveCounters& counters);

/// Renders the world; on_level sees the image after each refinement level (progressive
/// preview). The image is the same, bit for bit, for any thread count. Throws pips::Error for
/// bad settings (before any work) or an unknown AOV.
Image render(const World& world, const RenderSettings& settings, RenderReport* report = nullptr,
             const LevelImage& on_level = {}, const SampleProgress& progress = {});

} // namespace pips
