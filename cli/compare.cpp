// pips compare: RMSE and PSNR between two images.

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/numbers.h"
#include "core/image/image_io.h"
#include "core/image/metrics.h"
#include "core/io/memory.h"

namespace pips::cli {

namespace {

struct CompareOptions {
    std::string a, b;
    std::string encoding = "srgb";
};

} // namespace

Run add_compare(CLI::App& app) {
    auto o = std::make_shared<CompareOptions>();
    CLI::App* cmd = app.add_subcommand(
        "compare", "Print the RMSE and PSNR (peak 1) between two images of the same size");
    cmd->add_option("a", o->a, "First image (PNG, JPEG, PPM or EXR)")->required();
    cmd->add_option("b", o->b, "Second image")->required();
    cmd->add_option("--encoding", o->encoding,
                    "How 8/16-bit files are decoded before comparing: srgb (to linear) or linear")
        ->check(CLI::IsMember({"srgb", "linear"}))
        ->capture_default_str();
    return [o] {
        const Encoding e = o->encoding == "linear" ? Encoding::linear : Encoding::srgb;
        const auto read = [&](const std::string& path) {
            return naming_allocation_failure("reading the image " + shown(path),
                                             [&] { return read_image(path, e); });
        };
        const Image a = read(o->a);
        const Image b = read(o->b);
        const double r = rmse(a, b);
        const double p = psnr(a, b);
        std::printf("rmse %.9g\n", r);
        if (std::isinf(p) && p > 0)
            std::printf("psnr inf dB\n");
        else
            std::printf("psnr %.4f dB\n", p);
        return 0;
    };
}

} // namespace pips::cli
