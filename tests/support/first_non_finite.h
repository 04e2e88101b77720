#pragma once
// Where an image first holds a NaN or inf, without Catch2: the sanitizer executable
// (tests/fuzz/extreme_scenes_main.cpp) reports with it, and require_finite
// (tests/support/finite_image.h) asserts with it.

#include <cmath>
#include <cstddef>
#include <string>

#include "core/image/image.h"

namespace pips::test {

/// Where the first non-finite value of `image` is ("" when every value is finite): channel,
/// pixel and value, so that a failing test says which pixel to look at.
inline std::string first_non_finite(const Image& image) {
    const auto where = [&](const std::string& channel, std::size_t pixel, float v) {
        const std::size_t w = std::size_t(image.width > 0 ? image.width : 1);
        return channel + " at pixel (" + std::to_string(pixel % w) + ", " +
               std::to_string(pixel / w) + ") is " + std::to_string(v);
    };
    for (std::size_t i = 0; i < image.rgb.size(); ++i)
        if (!std::isfinite(image.rgb[i]))
            return where("rgb[" + std::to_string(i % 3) + "]", i / 3, image.rgb[i]);
    for (const Image::Channel& c : image.channels)
        for (std::size_t i = 0; i < c.values.size(); ++i)
            if (!std::isfinite(c.values[i])) return where(c.name, i, c.values[i]);
    return {};
}

} // namespace pips::test
