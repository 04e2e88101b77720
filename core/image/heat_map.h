#pragma once
// False-colour pictures of per-pixel numbers (samples per pixel, traversal cost): people would
// rather see where the work went than read it.

#include <vector>

#include "core/image/image.h"

namespace pips {

/// An RGB image of values (width * height, row-major) on a dark-to-bright ramp (black, violet,
/// red, orange, yellow, near white): lo maps to black, hi to the brightest, in log scale when
/// `log_scale` (values <= 0 then count as lo). Non-finite values are drawn magenta. The colours
/// are linear, so the PNG writer's sRGB encoding gives the ramp's sRGB stops exactly.
Image heat_map(const std::vector<float>& values, int width, int height, float lo, float hi,
               bool log_scale);

} // namespace pips
