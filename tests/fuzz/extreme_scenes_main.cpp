// The extreme scenes (tests/support/extreme_scenes.h) under AddressSanitizer and UBSan, without
// Catch2: each is compiled and rendered as the Catch2 test renders it
// (extreme_render_settings) and every pixel, AOVs included, must be finite. Prints the scene and
// the first bad pixel and exits 1 otherwise; a sanitizer report ends the process non-zero on its
// own (-fno-sanitize-recover=undefined). scripts/test runs it.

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
        try {
            const Image image =
                render(scene::compile_scene(s.description), test::extreme_render_settings());
            const std::string bad = test::first_non_finite(image);
            if (!bad.empty()) {
                std::printf("FAIL %s: %s\n", s.name.c_str(), bad.c_str());
                ++failures;
            } else {
                std::printf("ok   %s (lit %.2f)\n", s.name.c_str(),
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
