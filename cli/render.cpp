// pips render: render a built-in scene to PNG, EXR and/or PPM files.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include "cli/commands.h"
#include "cli/output_paths.h"
#include "core/error.h"
#include "core/image/image_io.h"
#include "core/render/whitted.h"
#include "scene/builtin.h"

namespace pips::cli {

namespace {

struct RenderOptions {
    std::string scene;
    std::vector<std::string> outputs;
    int width = 640;
    int height = 480;
    int spp = 4;
    int depth = 4;
    int threads = 0;
    std::vector<std::string> aovs;
    bool list = false;
    bool quiet = false;
};

int run_render(const RenderOptions& o) {
    if (o.list) {
        for (const std::string& name : scene::builtin_names())
            std::cout << name << "  " << scene::builtin_summary(name) << "\n";
        return 0;
    }
    const std::string name = o.scene.empty() ? scene::builtin_names().front() : o.scene;
    std::vector<std::string> outputs = o.outputs;
    if (outputs.empty()) {
        std::filesystem::create_directories("out");
        outputs = {"out/" + name + ".png", "out/" + name + ".exr"};
    }
    const World world = scene::builtin_scene(name);

    WhittedSettings settings;
    settings.width = o.width;
    settings.height = o.height;
    settings.samples_per_side = int(std::lround(std::sqrt(double(o.spp))));
    settings.max_depth = o.depth;
    settings.aovs = o.aovs;

    std::unique_ptr<tbb::global_control> limit;
    if (o.threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      std::size_t(o.threads));
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();

    RenderStats stats;
    const Image image = render_whitted(world, settings, &stats);
    for (const std::string& path : outputs) {
        write_image(image, path);
        std::cout << path << "\n";
    }
    if (!o.quiet) {
        const double rays = double(stats.camera_rays + stats.shadow_rays + stats.reflection_rays);
        std::fprintf(stderr,
                     "pips render: %s %dx%d, %d spp, %d thread%s: %.3f s, %.2f Mrays/s "
                     "(camera %llu, shadow %llu, reflection %llu)\n",
                     name.c_str(), o.width, o.height, o.spp, threads, threads == 1 ? "" : "s",
                     stats.seconds, rays / stats.seconds * 1e-6,
                     (unsigned long long)stats.camera_rays, (unsigned long long)stats.shadow_rays,
                     (unsigned long long)stats.reflection_rays);
    }
    return 0;
}

} // namespace

Run add_render(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand("render", "Render a scene to image files");
    cmd->add_option("scene", o->scene,
                    "Built-in scene name (default: " + scene::builtin_names().front() +
                        "; --list shows them)");
    cmd->add_option("-o,--output", o->outputs,
                    "Output file, by extension .png (8-bit sRGB), .exr (half RGB + AOVs) or .ppm; "
                    "repeatable (default: out/SCENE.png and out/SCENE.exr)")
        ->check(output_path_validator());
    cmd->add_option("-W,--width", o->width, "Image width in pixels")
        ->check(CLI::Range(1, 16384))
        ->capture_default_str();
    cmd->add_option("-H,--height", o->height, "Image height in pixels")
        ->check(CLI::Range(1, 16384))
        ->capture_default_str();
    cmd->add_option("--spp", o->spp, "Samples per pixel on a regular grid (a square: 1, 4, 9, ...)")
        ->check(CLI::Validator(
            [](std::string& s) -> std::string {
                const int n = std::stoi(s);
                const int r = int(std::lround(std::sqrt(double(n))));
                if (n < 1 || r * r != n || n > 1024)
                    return "--spp must be a square from 1 to 1024, got " + s;
                return {};
            },
            "SQUARE"))
        ->capture_default_str();
    cmd->add_option("--depth", o->depth, "Maximum mirror bounces")
        ->check(CLI::Range(0, 64))
        ->capture_default_str();
    cmd->add_option("-j,--threads", o->threads, "Worker threads (0: all cores)")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    cmd->add_option("--aov", o->aovs, "Extra EXR channel: depth, normal (repeatable)")
        ->check(CLI::IsMember(whitted_aov_names()));
    cmd->add_flag("--list", o->list, "List the built-in scenes and exit");
    cmd->add_flag("-q,--quiet", o->quiet, "No statistics line on stderr");
    return [o] { return run_render(*o); };
}

} // namespace pips::cli
