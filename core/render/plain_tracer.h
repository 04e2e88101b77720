#pragma once
// The plain tracer: a loop over every primitive per ray, Whitted shading with hard shadows.
// It renders the built-in test scene until the BVH and the batched renderer replace it, and
// stays afterwards as the brute-force reference those are checked against.

#include <cstdint>
#include <string>
#include <vector>

#include "core/image/image.h"
#include "core/world.h"

namespace pips {

struct PlainSettings {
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

/// The AOV names render_plain accepts.
const std::vector<std::string>& plain_aov_names();

/// Renders in 16x16 tiles in parallel (TBB); the image does not depend on the thread count.
/// Throws pips::Error for an unknown AOV or a size below 1x1.
Image render_plain(const World& world, const PlainSettings& settings, RenderStats* stats = nullptr);

/// The closest hit of one ray against every primitive: what a pixel sees.
struct PlainHit {
    bool hit = false;
    float t = kInf;
    Vec3 normal; ///< unit geometric normal, facing the ray's origin
    int material = -1;
};
PlainHit trace_plain(const World& world, const Ray& ray);

} // namespace pips
