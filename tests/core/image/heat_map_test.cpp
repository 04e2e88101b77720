// core/image/heat_map.h: the ramp's ends, its order, log scale and non-finite values.

#include <cmath>
#include <limits>

#include "core/image/heat_map.h"
#include "core/image/srgb.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

float brightness(const Image& img, int x) {
    const float* p = img.pixel(x, 0);
    return p[0] + p[1] + p[2];
}

} // namespace

TEST_CASE("heat maps run dark to bright, in linear or log scale", "[image][heat_map]") {
    std::vector<float> v;
    for (int i = 0; i <= 64; ++i) v.push_back(float(i));
    const Image lin = heat_map(v, 65, 1, 0.0f, 64.0f, false);
    CHECK(brightness(lin, 0) < 0.01f); // lo: black
    CHECK(brightness(lin, 64) > 2.0f); // hi: near white
    for (int x = 1; x <= 64; ++x) CHECK(brightness(lin, x) >= brightness(lin, x - 1));
    // Log scale from 1 to 64: 8 sits in the middle, as 32 does in linear scale.
    const Image lg = heat_map(v, 65, 1, 1.0f, 64.0f, true);
    CHECK(brightness(lg, 8) == Approx(brightness(lin, 32)).epsilon(1e-5));
    CHECK(brightness(lg, 0) == brightness(lg, 1)); // values <= lo count as lo
    // The top stop's sRGB value comes back through the PNG encoding.
    CHECK(linear_to_srgb(lin.pixel(64, 0)[2]) == Approx(0.80f).margin(1e-4));
    // Outside the range: clamped; non-finite: magenta.
    const Image odd =
        heat_map({-5.0f, 1e9f, std::numeric_limits<float>::quiet_NaN()}, 3, 1, 0.0f, 64.0f, false);
    CHECK(brightness(odd, 0) == brightness(lin, 0));
    CHECK(brightness(odd, 1) == brightness(lin, 64));
    CHECK(odd.pixel(2, 0)[0] == 1.0f);
    CHECK(odd.pixel(2, 0)[1] == 0.0f);
    CHECK(odd.pixel(2, 0)[2] == 1.0f);
}
