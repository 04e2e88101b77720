#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/image/image.h"
#include "core/image/metrics.h"

#include "catch2/catch.hpp"

using pips::Image;

namespace {

Image filled(int w, int h, float value) {
    Image image(w, h);
    for (float& v : image.rgb) v = value;
    return image;
}

// Varied values, so that a bug pairing the wrong samples shows.
Image pattern(int w, int h) {
    Image image(w, h);
    for (std::size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = float(i % 17) / 16.0f;
    return image;
}

} // namespace

TEST_CASE("metrics: identical images", "[metrics]") {
    const Image a = pattern(9, 4);
    CHECK(pips::rmse(a, a) == 0.0);
    const double p = pips::psnr(a, a);
    CHECK(std::isinf(p));
    CHECK(p > 0);
    // Empty images are identical too.
    CHECK(pips::rmse(Image(), Image()) == 0.0);
    CHECK(std::isinf(pips::psnr(Image(), Image())));
}

TEST_CASE("metrics: constant difference", "[metrics]") {
    const Image a = filled(6, 5, 0.0f), b = filled(6, 5, 0.1f);
    CHECK(pips::rmse(a, b) == Approx(0.1).margin(1e-7));
    CHECK(pips::rmse(b, a) == pips::rmse(a, b));
    CHECK(pips::psnr(a, b) == Approx(20.0).margin(1e-5));
    // Same ratio on a 0..255 scale.
    CHECK(pips::psnr(filled(6, 5, 0.0f), filled(6, 5, 25.5f), 255.0) == Approx(20.0).margin(1e-5));
    CHECK(pips::psnr(a, filled(6, 5, 0.01f)) == Approx(40.0).margin(1e-4));
}

TEST_CASE("metrics: a single differing value", "[metrics]") {
    for (const int n : {1, 2, 4, 7, 16}) {
        INFO("N = " << n);
        const Image a = pattern(n, n);
        Image b = a;
        b.pixel(n - 1, n / 2)[1] += 1.0f;
        const double expected = std::sqrt(1.0 / (3.0 * n * n));
        CHECK(pips::rmse(a, b) == Approx(expected).epsilon(1e-6));
        CHECK(pips::psnr(a, b) == Approx(10.0 * std::log10(3.0 * n * n)).margin(1e-5));
        // All three channels of the pixel: 3 / (3 N^2).
        b.pixel(n - 1, n / 2)[0] += 1.0f;
        b.pixel(n - 1, n / 2)[2] += 1.0f;
        CHECK(pips::rmse(a, b) == Approx(1.0 / n).epsilon(1e-6));
    }
}

TEST_CASE("metrics: extra channels are not compared", "[metrics]") {
    Image a = pattern(3, 3), b = pattern(3, 3);
    a.add_channel("depth")[0] = 5.0f;
    CHECK(pips::rmse(a, b) == 0.0);
}

TEST_CASE("metrics: accumulated in double", "[metrics]") {
    // 3 million equal squared differences: a float sum would be off by far more than 1e-9.
    const Image a = filled(1000, 1000, 0.5f), b = filled(1000, 1000, 0.5001f);
    const double d = double(0.5001f) - double(0.5f);
    CHECK(pips::rmse(a, b) == Approx(d).epsilon(1e-9));
}

TEST_CASE("metrics: different sizes are a pips::Error", "[metrics]") {
    CHECK_THROWS_MATCHES(pips::rmse(Image(4, 3), Image(5, 3)), pips::Error,
                         Catch::Message("cannot compare images of different sizes: 4x3 and 5x3"));
    // Same pixel count, other shape.
    CHECK_THROWS_MATCHES(pips::psnr(Image(4, 3), Image(3, 4)), pips::Error,
                         Catch::Message("cannot compare images of different sizes: 4x3 and 3x4"));
}

TEST_CASE("metrics: NaN and infinity propagate", "[metrics]") {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const Image a = pattern(4, 4);
    SECTION("NaN in one image") {
        Image b = a;
        b.pixel(2, 1)[0] = nan;
        CHECK(std::isnan(pips::rmse(a, b)));
        CHECK(std::isnan(pips::rmse(b, a)));
        CHECK(std::isnan(pips::psnr(a, b)));
    }
    SECTION("NaN at the same place in both") {
        Image b = a;
        b.pixel(2, 1)[0] = nan;
        CHECK(std::isnan(pips::rmse(b, b)));
        CHECK(std::isnan(pips::psnr(b, b)));
    }
    SECTION("infinity in one image") {
        Image b = a;
        b.pixel(0, 3)[2] = inf;
        CHECK(pips::rmse(a, b) == inf);
        CHECK(pips::psnr(a, b) == -std::numeric_limits<double>::infinity());
    }
    SECTION("infinity in both: inf - inf is NaN") {
        Image b = a;
        b.pixel(0, 3)[2] = inf;
        CHECK(std::isnan(pips::rmse(b, b)));
    }
}

TEST_CASE("metrics: the PSNR peak must be positive and finite", "[metrics]") {
    const Image a = pattern(2, 2);
    CHECK_THROWS_AS(pips::psnr(a, a, 0.0), pips::Error);
    CHECK_THROWS_AS(pips::psnr(a, a, -1.0), pips::Error);
    CHECK_THROWS_AS(pips::psnr(a, a, std::numeric_limits<double>::infinity()), pips::Error);
    CHECK_THROWS_AS(pips::psnr(a, a, std::numeric_limits<double>::quiet_NaN()), pips::Error);
}
