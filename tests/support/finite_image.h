#pragma once
// The one check every test that renders an image makes: no NaN or inf reaches a pixel, in the
// RGB values or in any extra channel (AOV).

#include <string>

#include "core/image/image.h"
#include "tests/support/first_non_finite.h"

#include "catch2/catch.hpp"

namespace pips::test {

/// Fails the test (REQUIRE) when any value of `image` is NaN or infinite.
inline void require_finite(const Image& image) {
    INFO("image " << image.width << "x" << image.height);
    REQUIRE(image.rgb.size() == image.pixel_count() * 3);
    const std::string bad = first_non_finite(image);
    INFO(bad);
    REQUIRE(bad.empty());
}

} // namespace pips::test
