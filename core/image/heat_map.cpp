#include "core/image/heat_map.h"

#include <algorithm>
#include <cmath>

#include "core/image/srgb.h"

namespace pips {

namespace {

/// The ramp's stops in sRGB, evenly spaced over [0, 1].
constexpr float kStops[][3] = {{0.00f, 0.00f, 0.02f}, {0.34f, 0.06f, 0.43f}, {0.73f, 0.17f, 0.33f},
                               {0.96f, 0.47f, 0.10f}, {0.99f, 0.80f, 0.18f}, {0.99f, 0.99f, 0.80f}};
constexpr int kSegments = int(sizeof kStops / sizeof kStops[0]) - 1;

} // namespace

Image heat_map(const std::vector<float>& values, int width, int height, float lo, float hi,
               bool log_scale) {
    Image image(width, height);
    auto level = [&](float v) {
        if (log_scale) {
            const float a = std::log(std::max(lo, 1e-30f)), b = std::log(std::max(hi, 1e-30f));
            const float x = std::log(std::max(v, std::max(lo, 1e-30f)));
            return b > a ? (x - a) / (b - a) : 0.0f;
        }
        return hi > lo ? (v - lo) / (hi - lo) : 0.0f;
    };
    for (std::size_t i = 0; i < image.pixel_count() && i < values.size(); ++i) {
        float* out = image.rgb.data() + 3 * i;
        if (!std::isfinite(values[i])) {
            out[0] = 1.0f, out[1] = 0.0f, out[2] = 1.0f;
            continue;
        }
        const float x = std::clamp(level(values[i]), 0.0f, 1.0f) * float(kSegments);
        const int s = std::min(int(x), kSegments - 1);
        const float f = x - float(s);
        for (int k = 0; k < 3; ++k)
            out[k] = srgb_to_linear(kStops[s][k] + f * (kStops[s + 1][k] - kStops[s][k]));
    }
    return image;
}

} // namespace pips
