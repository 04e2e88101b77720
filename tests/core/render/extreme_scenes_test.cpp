// Issue 17: valid but extreme scenes (tests/support/extreme_scenes.h) render through the
// adaptive sampler and the area-light refinement without a NaN or inf in any pixel, and show
// what each promises (lit where something is hit).

#include <algorithm>
#include <chrono>

#include "core/render/render.h"
#include "scene/compile.h"
#include "tests/support/extreme_scenes.h"
#include "tests/support/finite_image.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

RenderSettings extreme_settings() {
    RenderSettings s;
    s.sampling.width = 32, s.sampling.height = 24;
    s.sampling.spp_min = 1, s.sampling.spp_max = 16;
    s.shadow_samples = 4, s.shadow_refine = 2;
    s.aovs = {"spp", "depth", "normal", "albedo", "cost"};
    return s;
}

double mean(const std::vector<float>& v) {
    double sum = 0;
    for (float x : v) sum += x;
    return v.empty() ? 0.0 : sum / double(v.size());
}

/// Renders one extreme scene and checks it: every value finite, lit where it promises.
void check_scene(const test::ExtremeScene& s) {
    INFO(s.name << ": " << s.what);
    const World world = scene::compile_scene(s.description);
    const auto start = std::chrono::steady_clock::now();
    RenderReport report;
    const Image image = render(world, extreme_settings(), &report);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    INFO("rendered in " << seconds << " s, " << report.samples << " samples");
    test::require_finite(image);
    CHECK(test::lit_fraction(image.rgb) >= s.min_lit_fraction);
    // Every pixel got at least one sample and none more than the maximum.
    CHECK(report.max_spp <= 16);
    CHECK(report.samples >= image.pixel_count());
}

} // namespace

TEST_CASE("extreme scenes render with every pixel finite", "[render][extreme]") {
    const auto scenes = test::extreme_scenes(std::string(PIPS_TEST_TMP) + "/extreme");
    REQUIRE(scenes.size() >= 21);
    for (const test::ExtremeScene& s : scenes)
        if (s.known_issue.empty()) SECTION(s.name) {
                check_scene(s);
            }
}

// The cases found wrong and not fixed yet (ExtremeScene::known_issue): run, so that a fix shows,
// but allowed to fail until then.
TEST_CASE("extreme scenes with known issues", "[render][extreme][!mayfail]") {
    const auto scenes = test::extreme_scenes(std::string(PIPS_TEST_TMP) + "/extreme");
    for (const test::ExtremeScene& s : scenes)
        if (!s.known_issue.empty()) SECTION(s.name) {
                INFO("known issue: " << s.known_issue);
                check_scene(s);
            }
}

TEST_CASE("the 1000 lights add up to more than any one of them", "[render][extreme]") {
    const auto scenes = test::extreme_scenes(std::string(PIPS_TEST_TMP) + "/extreme");
    const auto it = std::find_if(scenes.begin(), scenes.end(),
                                 [](const auto& s) { return s.name == "lights_1000"; });
    REQUIRE(it != scenes.end());
    scene::Description one = it->description;
    one.lights.resize(1);
    RenderSettings settings = extreme_settings();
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
