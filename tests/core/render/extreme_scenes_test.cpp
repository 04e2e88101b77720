// Valid but extreme scenes (tests/support/extreme_scenes.h) render through the
// adaptive sampler and the area-light refinement without a NaN or inf in any pixel, and show
// what each promises (lit where something is hit).

#include <algorithm>
#include <cmath>

#include "core/render/render.h"
#include "scene/compile.h"
#include "tests/support/extreme_scenes.h"
#include "tests/support/finite_image.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

double mean(const std::vector<float>& v) {
    double sum = 0;
    for (float x : v) sum += x;
    return v.empty() ? 0.0 : sum / double(v.size());
}

/// Renders one extreme scene and checks it: every value finite, lit where it promises.
void check_scene(const test::ExtremeScene& s) {
    INFO(s.name << ": " << s.what);
    const World world = scene::compile_scene(s.description);
    RenderReport report;
    const Image image = render(world, test::extreme_render_settings(), &report);
    INFO(report.samples << " samples");
    test::require_finite(image);
    CHECK(test::lit_fraction(image.rgb) >= s.min_lit_fraction);
    // Every pixel got at least one sample and none more than the maximum.
    CHECK(report.max_spp <= 16);
    CHECK(report.samples >= image.pixel_count());
}

} // namespace

TEST_CASE("extreme scenes render with every pixel finite", "[render][extreme]") {
    const auto scenes = test::extreme_scenes(std::string(PIPS_TEST_TMP) + "/extreme");
    REQUIRE(scenes.size() >= 22);
    for (const test::ExtremeScene& s : scenes) SECTION(s.name) {
            check_scene(s);
        }
}

// A scene scaled by a power of two is the same scene to the bit: rendered at 2^97 (about 1e30)
// and at 2^-103 (about 1e-30) it must look as at scale 1 (its point light has no falloff).
// Upward the image matches to float rounding: what differs are the sphere's normals, taken
// from the foot of the perpendicular in the test's rescaled branch. Downward the offset of
// spawned rays near the origin, a fixed 2^-16 at scale 1 and capped at 2^-11 of the ray's
// magnitude for a tiny scene (core/math/offset.h), moves shadow-ray origins by up to 1% of
// the scene's unit: measured RMSE 0.0047, largest difference 0.049 on a 0..1 scale.
TEST_CASE("coordinates scaled by 2^97 and 2^-103 render as at scale 1", "[render][extreme]") {
    RenderSettings settings = test::extreme_render_settings();
    settings.aovs.clear();
    const Image unit =
        render(scene::compile_scene(test::scaled_coordinates(0).description), settings);
    test::require_finite(unit);
    REQUIRE(test::lit_fraction(unit.rgb) > 0.5f);
    const auto check = [&](int exponent, double max_rmse, double max_difference) {
        INFO("scale 2^" << exponent);
        const Image image =
            render(scene::compile_scene(test::scaled_coordinates(exponent).description), settings);
        test::require_finite(image);
        REQUIRE(image.rgb.size() == unit.rgb.size());
        double squares = 0, largest = 0;
        for (std::size_t i = 0; i < image.rgb.size(); ++i) {
            const double d = double(image.rgb[i]) - double(unit.rgb[i]);
            squares += d * d;
            largest = std::max(largest, std::fabs(d));
        }
        const double error = std::sqrt(squares / double(image.rgb.size()));
        INFO("RMSE " << error << ", largest difference " << largest);
        CHECK(error <= max_rmse);
        CHECK(largest <= max_difference);
    };
    check(20, 0.0, 0.0); // nothing extreme: every bit the same
    check(97, 1e-6, 1e-5);
    check(-103, 0.01, 0.1);
}

TEST_CASE("the 1000 lights add up to more than any one of them", "[render][extreme]") {
    const auto scenes = test::extreme_scenes(std::string(PIPS_TEST_TMP) + "/extreme");
    const auto it = std::find_if(scenes.begin(), scenes.end(),
                                 [](const auto& s) { return s.name == "lights_1000"; });
    REQUIRE(it != scenes.end());
    scene::Description one = it->description;
    one.lights.resize(1);
    RenderSettings settings = test::extreme_render_settings();
    settings.aovs.clear();
    const Image all = render(scene::compile_scene(it->description), settings);
    const Image single = render(scene::compile_scene(one), settings);
    test::require_finite(all);
    test::require_finite(single);
    // The material has no ambient colour: one light of 0.002 leaves the image nearly black,
    // and a thousand spread around make it hundreds of times brighter.
    INFO("mean of 1000 lights " << mean(all.rgb) << ", of one " << mean(single.rgb));
    CHECK(mean(all.rgb) > 0.05);
    CHECK(mean(all.rgb) > 50 * mean(single.rgb));
}
