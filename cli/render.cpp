// pips render: render a built-in scene with the adaptive sampler to PNG, EXR and/or PPM files.

#include "core/render/render.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include "cli/commands.h"
#include "cli/numbers.h"
#include "cli/output_paths.h"
#include "cli/progress.h"
#include "cli/ranks.h"
#include "core/error.h"
#include "core/image/heat_map.h"
#include "core/image/image_io.h"
#include "core/image/metrics.h"
#include "core/io/atomic_file.h"
#include "core/io/memory.h"
#include "core/render/render_memory.h"
#include "scene/builtin.h"
#include "scene/compile.h"
#include "scene/compile_memory.h"
#include "scene/load.h"
#include "simd/width.h"

namespace pips::cli {

namespace {

struct RenderOptions {
    std::string scene;
    std::vector<std::string> outputs;
    int width = 640;
    int height = 480;
    int spp = 0; ///< shorthand: spp_min = spp_max = spp (stratified)
    int spp_min = 1;
    int spp_max = 64;
    std::string refine = "error";
    float tolerance = 0.04f;
    std::vector<float> contrast = {0.4f, 0.3f, 0.6f};
    std::uint64_t seed = 0;
    int depth = 8;
    float cutoff = 1.0f / 256.0f;
    std::string shadow_rule = "corners";
    int shadow_samples = 0; ///< 0: the rule's default (shadow_defaults)
    int shadow_refine = 0;  ///< 0: the rule's default
    std::string fresnel = "none";
    std::string texture_filter = "on";
    int threads = 0;
    std::vector<std::string> aovs;
    std::string preview;
    std::string stats_json;
    std::string reference;
    bool list = false;
    bool quiet = false;
    std::string missing_textures = "error";
    bool broadcast_scene = false;
};

/// The files a render has written, removed again unless it keeps them: all outputs or none.
struct WrittenFiles {
    std::vector<std::string> paths;
    bool keep = false;
    ~WrittenFiles() {
        if (keep) return;
        std::error_code ec;
        for (const std::string& p : paths) std::filesystem::remove(p, ec);
    }
};

/// A CLI usage error (exit 2) for settings CLI11 cannot check alone, before any work.
[[noreturn]] void bad_setting(const std::string& what) {
    throw CLI::ValidationError(what);
}

std::string json_number(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

void write_stats_json(const std::string& path, const std::string& scene, const RenderOptions& o,
                      const RenderReport& r, int threads, const std::vector<RankLine>& ranks) {
    const std::uint64_t total =
        r.camera_rays + r.shadow_rays + r.reflection_rays + r.refraction_rays;
    std::string j = "{\n";
    j += "  \"scene\": \"" + scene + "\",\n";
    j += "  \"width\": " + std::to_string(o.width) + ",\n";
    j += "  \"height\": " + std::to_string(o.height) + ",\n";
    j += "  \"threads\": " + std::to_string(threads) + ",\n";
    j += "  \"seconds\": " + json_number(r.seconds) + ",\n";
    j += "  \"shading_seconds\": " + json_number(r.shading_seconds) + ",\n";
    j += "  \"rays\": {\"camera\": " + std::to_string(r.camera_rays) +
         ", \"shadow\": " + std::to_string(r.shadow_rays) +
         ", \"reflection\": " + std::to_string(r.reflection_rays) +
         ", \"refraction\": " + std::to_string(r.refraction_rays) +
         ", \"total\": " + std::to_string(total) + "},\n";
    j += "  \"samples_per_pixel\": {\"mean\": " + json_number(r.mean_spp) +
         ", \"max\": " + std::to_string(r.max_spp) + ", \"histogram\": {";
    for (std::size_t k = 0; k < r.spp_histogram.size(); ++k)
        j += (k ? ", \"" : "\"") + std::to_string(1u << (2 * k)) +
             "\": " + std::to_string(r.spp_histogram[k]);
    j += "}},\n";
    j += "  \"levels\": " + std::to_string(r.levels);
    if (!ranks.empty()) {
        j += ",\n  \"ranks\": [";
        for (std::size_t k = 0; k < ranks.size(); ++k) {
            const RankLine& l = ranks[k];
            j += std::string(k ? "," : "") + "\n    {\"rank\": " + std::to_string(l.rank) +
                 ", \"host\": \"" + l.host + "\", \"threads\": " + std::to_string(l.threads) +
                 ", \"batches\": " + std::to_string(l.batches) +
                 ", \"samples\": " + std::to_string(l.samples) +
                 ", \"rays\": " + std::to_string(l.rays) +
                 ", \"busy_seconds\": " + json_number(l.busy_seconds) + ", \"rays_per_second\": " +
                 json_number(r.seconds > 0 ? double(l.rays) / r.seconds : 0.0) + "}";
        }
        j += "\n  ]";
    }
    j += "\n}\n";
    write_atomically(path, [&](const std::string& temp) {
        std::ofstream out(temp, std::ios::binary);
        out << j;
        if (!out.flush()) throw Error("cannot write '" + path + "'");
    });
}

/// Area-light samples and refinement left unset take the rule's own defaults: 64 and 4 for
/// corners, the seed tracer's 9 and 2 for seed (so `--shadow-rule seed` alone is the seed's
/// rule exactly).
void shadow_defaults(RenderOptions& o) {
    const bool seed = o.shadow_rule == "seed";
    if (o.shadow_samples == 0) o.shadow_samples = seed ? 9 : 64;
    if (o.shadow_refine == 0) o.shadow_refine = seed ? 2 : 4;
}

/// What must be the same on every rank of an MPI render for the image to be rank 0's alone:
/// the settings that shape it, the scene, and the packet width of the build.
std::string settings_fingerprint(const RenderOptions& o, const std::string& scene) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%s %dx%d spp %d-%d refine %s tolerance %.9g contrast %.9g,%.9g,%.9g seed %llu "
                  "depth %d cutoff %.9g shadow %s %d/%d fresnel %s filter %s missing %s, %d-wide",
                  scene.c_str(), o.width, o.height, o.spp_min, o.spp_max, o.refine.c_str(),
                  double(o.tolerance), double(o.contrast[0]), double(o.contrast[1]),
                  double(o.contrast[2]), (unsigned long long)o.seed, o.depth, double(o.cutoff),
                  o.shadow_rule.c_str(), o.shadow_samples, o.shadow_refine, o.fresnel.c_str(),
                  o.texture_filter.c_str(), o.missing_textures.c_str(), W);
    return buf;
}

int render_command(RenderOptions o, const std::shared_ptr<JobHandle>& job);

/// Under mpirun, rank 0's errors are printed here, before the job ends (fail_job): the other
/// ranks are released only then.
int run_render(const RenderOptions& o) {
    if (o.list) return render_command(o, nullptr);
    const std::shared_ptr<JobHandle> job = start_job();
    if (!job || job_rank(*job) != 0) return render_command(o, job);
    try {
        return render_command(o, job);
    } catch (const Error& e) {
        return fail_job(*job, e.what());
    }
}

int render_command(RenderOptions o, const std::shared_ptr<JobHandle>& job) {
    if (o.list) {
        for (const std::string& name : scene::builtin_names())
            std::cout << name << "  " << scene::builtin_summary(name) << "\n";
        return 0;
    }
    RenderSettings settings;
    if (o.spp > 0) o.spp_min = o.spp_max = o.spp;
    shadow_defaults(o);
    settings.sampling.width = o.width;
    settings.sampling.height = o.height;
    settings.sampling.spp_min = o.spp_min;
    settings.sampling.spp_max = o.spp_max;
    if (o.contrast.size() != 3) bad_setting("--contrast takes three thresholds R,G,B");
    settings.sampling.contrast = {o.contrast[0], o.contrast[1], o.contrast[2]};
    settings.sampling.refine = o.refine == "mitchell" ? RefineRule::mitchell : RefineRule::error;
    settings.sampling.tolerance = o.tolerance;
    settings.sampling.seed = o.seed;
    settings.max_depth = o.depth;
    settings.cutoff = o.cutoff;
    settings.shadow_samples = o.shadow_samples;
    settings.shadow_refine = o.shadow_refine;
    settings.shadow_rule = o.shadow_rule == "seed" ? ShadowRule::seed : ShadowRule::corners;
    settings.schlick = o.fresnel == "schlick";
    settings.filter_textures = o.texture_filter == "on";
    settings.aovs = o.aovs;
    check_spp_range(o.spp_min, o.spp_max);
    try {
        check_adaptive_settings(settings.sampling);
    } catch (const Error& e) {
        bad_setting(e.what());
    }
    const std::string name = o.scene.empty() ? scene::builtin_names().front() : o.scene;
    // A built-in name, else a scene file when it looks like one (else the built-in error, which
    // lists the scenes there are).
    const auto& names = scene::builtin_names();
    std::error_code ec;
    const bool is_file = std::find(names.begin(), names.end(), name) == names.end() &&
                         (name.find('/') != std::string::npos ||
                          name.find('.') != std::string::npos || std::filesystem::exists(name, ec));
    const std::string stem = is_file ? std::filesystem::path(name).stem().string() : name;
    std::vector<std::string> outputs = o.outputs;
    // Under mpirun every rank runs this; rank 0 reads the reference, writes the files and
    // prints, the others shade what it sends them (core/mpi/batch_farm.h).
    const bool root = !job || job_rank(*job) == 0;
    if (outputs.empty()) outputs = {"out/" + stem + ".png", "out/" + stem + ".exr"};
    const auto warn = [root](const scene::Warning& w) {
        if (root) std::cerr << scene::format_warning(w) << "\n";
    };
    scene::CompileOptions compile;
    compile.missing_textures_warn = o.missing_textures == "warn";
    // Read the reference before the render, so a bad path costs no work.
    Image reference;
    std::optional<World> world;
    std::string failed; // this rank's error, agreed on by all ranks before any work
    try {
        if (root && o.outputs.empty()) make_output_folder("out");
        // What the render needs whatever the scene, before the scene costs any time.
        const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
        if (root)
            require_memory(render_subject(settings),
                           render_memory(settings, int(outputs.size()), threads).least);
        if (root && !o.reference.empty()) {
            reference = read_image(o.reference, Encoding::srgb);
            if (reference.width != o.width || reference.height != o.height)
                throw Error("reference '" + o.reference + "' is " +
                            std::to_string(reference.width) + "x" +
                            std::to_string(reference.height) + ", the render " +
                            std::to_string(o.width) + "x" + std::to_string(o.height));
        }
        naming_allocation_failure("reading and building the scene " + shown(name), [&] {
            if (!is_file) {
                world.emplace(scene::builtin_scene(name));
            } else if (job && o.broadcast_scene) {
                world.emplace(broadcast_scene(*job, name, warn, compile));
            } else {
                const scene::Description d = scene::load_scene(name, {}, warn);
                if (root)
                    require_memory("the scene " + shown(name) + " (" +
                                       std::to_string(d.triangle_count()) + " triangles)",
                                   scene::compile_memory(d));
                world.emplace(scene::compile_scene(d, warn, nullptr, compile));
            }
        });
    } catch (const std::exception& e) {
        // Under mpirun every error goes to the agreement below, so that no rank is left waiting.
        if (!job) throw;
        failed = e.what();
    }
    if (job) {
        const std::string mismatch = check_same_settings(*job, settings_fingerprint(o, name));
        if (failed.empty()) failed = mismatch;
        const std::string error = job_agree(*job, failed);
        if (!error.empty()) return root ? fail_job(*job, error) : 1;
    }

    std::unique_ptr<tbb::global_control> limit;
    if (o.threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      std::size_t(o.threads));
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    if (!root) return serve(*job, *world, settings, threads) ? 0 : 1;

    LevelImage preview;
    if (!o.preview.empty())
        preview = [&](int level, int levels, const Image& image) {
            write_image(image, o.preview);
            if (!o.quiet)
                std::fprintf(stderr, "pips render: preview level %d of %d\n", level + 1, levels);
        };
    ProgressLine meter(!o.quiet && isatty(STDERR_FILENO));
    RenderReport report;
    const SampleProgress progress = [&](const SamplingProgress& p) { meter.update(p); };
    std::vector<RankLine> ranks;
    std::string farm_line;
    const Image image = naming_allocation_failure("rendering " + render_subject(settings), [&] {
        return job ? render_on_ranks(*job, *world, settings, threads, &report, preview, progress,
                                     ranks, farm_line)
                   : render(*world, settings, &report, preview, progress);
    });
    meter.finish();
    // All outputs or none: a failure part-way removes the files this render wrote.
    WrittenFiles written;
    const auto write_output = [&](const Image& picture, const std::string& path) {
        naming_allocation_failure("writing " + shown(path), [&] { write_image(picture, path); });
        written.paths.push_back(path);
    };
    for (const std::string& path : outputs) write_output(image, path);
    // The spp and cost AOVs also as pictures (log scale), next to the first output.
    for (const Image::Channel& c : image.channels) {
        if (c.name != "spp" && c.name != "cost") continue;
        const std::filesystem::path first(outputs.front());
        const std::string path =
            (first.parent_path() / (first.stem().string() + "." + c.name + ".png")).string();
        const float top = *std::max_element(c.values.begin(), c.values.end());
        write_output(heat_map(c.values, image.width, image.height, 1.0f, std::max(top, 2.0f), true),
                     path);
    }
    for (const std::string& path : written.paths) std::cout << path << "\n";
    if (!o.reference.empty())
        std::printf("reference %s: rmse %.9g, psnr %.4f dB\n", o.reference.c_str(),
                    rmse(image, reference), psnr(image, reference));
    if (!o.stats_json.empty()) write_stats_json(o.stats_json, name, o, report, threads, ranks);
    written.keep = true;
    if (!o.quiet) {
        std::string histogram;
        for (std::size_t k = 0; k < report.spp_histogram.size(); ++k)
            if (report.spp_histogram[k])
                histogram += " <=" + std::to_string(1u << (2 * k)) + ":" +
                             std::to_string(report.spp_histogram[k]);
        const double rays = double(report.camera_rays + report.shadow_rays +
                                   report.reflection_rays + report.refraction_rays);
        std::fprintf(
            stderr,
            "pips render: %s %dx%d, %d-%d spp (mean %.2f, max %u), %d thread%s: %.3f s, "
            "%.2f Mrays/s (camera %llu, shadow %llu, reflection %llu, refraction %llu); pixels by "
            "samples%s\n",
            name.c_str(), o.width, o.height, o.spp_min, o.spp_max, report.mean_spp, report.max_spp,
            threads, threads == 1 ? "" : "s", report.seconds, rays / report.seconds * 1e-6,
            (unsigned long long)report.camera_rays, (unsigned long long)report.shadow_rays,
            (unsigned long long)report.reflection_rays, (unsigned long long)report.refraction_rays,
            histogram.c_str());
        for (const RankLine& l : ranks)
            std::fprintf(stderr,
                         "pips render: rank %d (%s, %d thread%s): %llu batches, %.2fM samples, "
                         "%.2fM rays, %.2f Mrays/s, busy %.0f%%\n",
                         l.rank, l.host.c_str(), l.threads, l.threads == 1 ? "" : "s",
                         (unsigned long long)l.batches, double(l.samples) * 1e-6,
                         double(l.rays) * 1e-6, double(l.rays) / report.seconds * 1e-6,
                         100.0 * l.busy_seconds / (report.seconds * std::max(l.threads, 1)));
        if (!farm_line.empty()) std::fprintf(stderr, "pips render: %s\n", farm_line.c_str());
    }
    return 0;
}

} // namespace

Run add_render(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand("render", "Render a scene to image files");
    cmd->add_option("scene", o->scene,
                    "Built-in scene name (default: " + scene::builtin_names().front() +
                        "; --list shows them), an Open Inventor .iv file or a Wavefront .obj mesh")
        ->check(non_empty()); // an empty word is a mistake (an unset variable), not the default
    cmd->add_option("-o,--output", o->outputs,
                    "Output file, by extension .png (8-bit sRGB), .exr (half RGB + AOVs) or .ppm; "
                    "repeatable (default: out/SCENE.png and out/SCENE.exr)")
        ->check(output_path_validator());
    cmd->add_option("-W,--width", o->width, "Image width in pixels")
        ->check(integer_in(1, 16384))
        ->capture_default_str();
    cmd->add_option("-H,--height", o->height, "Image height in pixels")
        ->check(integer_in(1, 16384))
        ->capture_default_str();
    cmd->add_option("--spp", o->spp,
                    "Stratified sampling: exactly N samples in every pixel (sets --spp-min and "
                    "--spp-max to N)")
        ->check(power_of_4(1024));
    cmd->add_option("--spp-min", o->spp_min, "Samples every pixel gets")
        ->check(power_of_4(1024))
        ->capture_default_str();
    cmd->add_option("--spp-max", o->spp_max, "Samples no pixel exceeds (adaptive refinement)")
        ->check(power_of_4(1024))
        ->capture_default_str();
    cmd->add_option("--refine", o->refine,
                    "Below pixel size, split a region where: error (its share of the pixel times "
                    "the colour difference around it exceeds --tolerance) or mitchell (the "
                    "contrast around it exceeds --contrast, the seed's rule)")
        ->check(CLI::IsMember({"error", "mitchell"}))
        ->capture_default_str();
    cmd->add_option("--tolerance", o->tolerance,
                    "--refine error: how far a region may move its pixel (linear RGB) and stay "
                    "unsplit")
        ->check(real_in(0.0, 1e30, true))
        ->capture_default_str();
    cmd->add_option("--contrast", o->contrast,
                    "Split thresholds R,G,B of Mitchell's contrast, each in (0, 1]")
        ->delimiter(',')
        ->expected(3)
        ->check(real_in(0.0, 1.0, true))
        ->capture_default_str();
    cmd->add_option("--seed", o->seed, "Seed of the sample positions")
        ->check(seed_value())
        ->capture_default_str();
    cmd->add_option("--preview", o->preview,
                    "Write the image after every refinement level to FILE, coarse to fine")
        ->check(output_path_validator());
    cmd->add_option("--stats-json", o->stats_json, "Write time, rays and samples to FILE (JSON)")
        ->check(output_file_validator());
    cmd->add_option("--reference", o->reference,
                    "Print the RMSE and PSNR of the result against this image (same size)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--shadow-rule", o->shadow_rule,
                    "Area lights: corners (rays to the light's corners and a few Sobol points "
                    "find the penumbra, which alone gets the rest) or seed (a jittered grid, "
                    "refined where its rays disagree)")
        ->check(CLI::IsMember({"corners", "seed"}))
        ->capture_default_str();
    cmd->add_option("--shadow-samples", o->shadow_samples,
                    "Area lights, a square: corners: Sobol rays in the penumbra (default 64); "
                    "seed: first rays, on a jittered n x n grid (default 9)")
        ->check(square_up_to(1024));
    cmd->add_option("--shadow-refine", o->shadow_refine,
                    "Area lights: corners: the first pass sends 1/R^2 of the samples with the 4 "
                    "corners (default 4); seed: a grid R times finer in the penumbra (default "
                    "2); 1: no refinement")
        ->check(integer_in(1, 8));
    cmd->add_option("--fresnel", o->fresnel,
                    "Transparent surfaces: none (all refracts, as the seed) or schlick (Schlick's "
                    "Fresnel term sends part to the mirror ray)")
        ->check(CLI::IsMember({"none", "schlick"}))
        ->capture_default_str();
    cmd->add_option("--texture-filter", o->texture_filter,
                    "on: texture lookups blend mip levels over each sample's share of the image "
                    "(ray cones); off: the finest level only")
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
    cmd->add_option("--cutoff", o->cutoff,
                    "No secondary ray whose weight is below this in every channel")
        ->check(real_in(0.0, 1.0))
        ->capture_default_str();
    cmd->add_option("--depth", o->depth, "Maximum bounces (mirror or refraction)")
        ->check(integer_in(0, 64))
        ->capture_default_str();
    cmd->add_option("-j,--threads", o->threads, "Worker threads (0: all cores)")
        ->check(integer_in(0, 1024))
        ->capture_default_str();
    cmd->add_option("--aov", o->aovs,
                    "Extra EXR channel: spp, depth, normal, albedo, cost (repeatable; spp and "
                    "cost also as heat maps STEM.spp.png, STEM.cost.png)")
        ->check(CLI::IsMember(render_aov_names()));
    cmd->add_option("--missing-textures", o->missing_textures,
                    "A texture file that cannot be read: error (exit 1) or warn (render without "
                    "that map)")
        ->check(CLI::IsMember({"error", "warn"}))
        ->capture_default_str();
    cmd->add_flag("--broadcast-scene", o->broadcast_scene,
                  "Under mpirun: rank 0 reads the scene file and its .csg and textures and sends "
                  "them to the other ranks (for clusters without a shared file system)");
    cmd->add_flag("--list", o->list, "List the built-in scenes and exit");
    cmd->add_flag("-q,--quiet", o->quiet, "No statistics line on stderr");
    return [o] { return run_render(*o); };
}

} // namespace pips::cli
