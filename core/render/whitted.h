#pragma once
// The Whitted renderer of the foundation: one ray at a time through the BVH, hard shadows from
// point lights, mirror reflection. The batched adaptive renderer replaces it.

#include <cstdint>
#include <string>
#include <vector>

#include "core/image/image.h"
#include "core/world.h"

namespace pips {

struct WhittedSettings {
    int width = 640;
    int height = 480;
    int samples_per_side = 2;      ///< a regular n x n grid of samples in every pixel
    int max_depth = 4;             ///< mirror bounces
    std::vector<std::string> aovs; ///< extra channels: "depth", "normal"
};

struct RenderStats {
    std::uint64_t camera_rays = 0;
    std::uint64_t shadow_rays = 0;
    std::uint64_t reflection_rays = 0;
    double seconds = 0.0;
};

/// Secondary rays a shading call traced.
struct WhittedCounters {
    std::uint64_t shadow = 0;
    std::uint64_t reflection = 0;
};

/// What a ray that found `hit` (prim < 0: nothing) sees: emission, ambient, Phong from the
/// point lights with hard shadows, and mirror reflection down to max_depth bounces (secondary
/// rays one at a time).
Vec3 whitted_shade_hit(const World& world, const Ray& ray, const Hit& hit, int depth, int max_depth,
                       WhittedCounters& counters);

/// The AOV names render_whitted accepts.
const std::vector<std::string>& whitted_aov_names();

/// Renders in 16x16 tiles in parallel (TBB); the image does not depend on the thread count.
/// Throws pips::Error for an unknown AOV or a size below 1x1.
Image render_whitted(const World& world, const WhittedSettings& settings,
                     RenderStats* stats = nullptr);

} // namespace pips
