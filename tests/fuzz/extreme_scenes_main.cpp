// The extreme scenes of issue 17 (tests/support/extreme_scenes.h) under AddressSanitizer and
// UBSan, without Catch2: each is compiled and rendered at 32x24 (1 to 16 samples per pixel, so
// the adaptive sampler and the area-light refinement run) and every pixel, AOVs included, must
// be finite. Prints the scene and the first bad pixel and exits 1 otherwise; a sanitizer report
// ends the process non-zero on its own (-fno-sanitize-recover=undefined). scripts/test runs it.

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>

#include "core/render/render.h"
#include "scene/compile.h"
#include "tests/support/extreme_scenes.h"
#include "tests/support/first_non_finite.h"

int main(int argc, char** argv) {
    using namespace pips;
    const std::filesystem::path scratch =
        argc > 1 ? std::filesystem::path(argv[1])
                 : std::filesystem::temp_directory_path() / "pips_extreme_scenes";
    int failures = 0;
    for (const test::ExtremeScene& s : test::extreme_scenes(scratch)) {
        const auto start = std::chrono::steady_clock::now();
        try {
            const World world = scene::compile_scene(s.description);
            RenderSettings settings;
            settings.sampling.width = 32, settings.sampling.height = 24;
            settings.sampling.spp_min = 1, settings.sampling.spp_max = 16;
            settings.shadow_samples = 4, settings.shadow_refine = 2;
            settings.aovs = {"spp", "depth", "normal", "albedo", "cost"};
            const Image image = render(world, settings);
            const std::string bad = test::first_non_finite(image);
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (!bad.empty()) {
                std::printf("FAIL %s: %s\n", s.name.c_str(), bad.c_str());
                ++failures;
            } else {
                std::printf("ok   %s (%.2f s, lit %.2f)\n", s.name.c_str(), seconds,
                            double(test::lit_fraction(image.rgb)));
            }
        } catch (const std::exception& e) {
            std::printf("FAIL %s: %s\n", s.name.c_str(), e.what());
            ++failures;
        }
        std::fflush(stdout);
    }
    return failures == 0 ? 0 : 1;
}
