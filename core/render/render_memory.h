#pragma once
// What a render needs in memory that is known before it starts: the sampler's grids, sums and
// lists for every pixel (core/render/adaptive.cpp), the grids below pixels that --spp-min forces
// on every pixel, the film and its extra channels, and the images the writers encode.

#include <cstdint>
#include <string>

#include "core/render/render.h"

namespace pips {

struct RenderMemory {
    /// What the render takes whatever the scene: every pixel refined to spp_min, none further.
    std::uint64_t least = 0;
    /// When every pixel refines to spp_max.
    std::uint64_t most = 0;
};

/// The estimate for these settings, `outputs` image files written at the end and `threads`
/// threads shading at once.
RenderMemory render_memory(const RenderSettings& settings, int outputs, int threads);

/// "a 640x480 render up to 64 spp": how require_memory names a render.
std::string render_subject(const RenderSettings& settings);

} // namespace pips
