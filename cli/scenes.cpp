// pips scenes, pips export, pips animate: the seed's built-in scenes listed, written out as
// editable files, and the bendcard animation rendered frame by frame.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "cli/commands.h"
#include "cli/numbers.h"
#include "cli/output_paths.h"
#include "cli/ranks.h"
#include "core/error.h"
#include "core/image/image_io.h"
#include "core/io/memory.h"
#include "core/render/render.h"
#include "core/render/render_memory.h"
#include "scene/builtin.h"
#include "scene/card_textures.h"
#include "scene/compile.h"
#include "scene/iv_write.h"
#include "scene/pov_write.h"
#include "scene/seed_scenes.h"

extern char** environ;

namespace pips::cli {

namespace fs = std::filesystem;

namespace {

/// Copies every texture the scene names into dir/textures and points the maps there.
void localise_textures(scene::Description& d, const fs::path& dir) {
    const fs::path textures = dir / "textures";
    std::error_code ec;
    fs::create_directories(textures, ec);
    if (!fs::is_directory(textures))
        throw Error(textures.string() + ": cannot create the texture folder");
    for (scene::Material& m : d.materials)
        for (scene::TextureMap& map : m.maps) {
            if (map.path.empty()) continue;
            const fs::path to = textures / fs::path(map.path).filename();
            if (!fs::exists(to)) {
                fs::copy_file(map.path, to, fs::copy_options::overwrite_existing, ec);
                if (ec)
                    throw Error("cannot copy '" + map.path + "' to '" + to.string() +
                                "': " + ec.message());
            }
            map.path = to.string();
        }
}

/// Where an executable is on PATH, or empty.
std::string find_on_path(const std::string& exe) {
    const char* path = std::getenv("PATH");
    if (!path) return {};
    std::string p = path;
    std::size_t start = 0;
    while (start <= p.size()) {
        std::size_t end = p.find(':', start);
        if (end == std::string::npos) end = p.size();
        const fs::path candidate = fs::path(p.substr(start, end - start)) / exe;
        std::error_code ec;
        if (end > start && fs::exists(candidate, ec)) return candidate.string();
        start = end + 1;
    }
    return {};
}

/// Runs argv[0] with the arguments (no shell); returns its exit status, or -1.
int run_program(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, args[0].c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
    int status = 0;
    if (waitpid(pid, &status, 0) < 0) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct ExportOptions {
    std::string scene, dir;
    bool quiet = false;
    bool pov = false;
    scene::PovOptions pov_options;
};

struct AnimateOptions {
    std::string scene = "bendcard";
    std::string dir;
    int frames = scene::kBendcardFrames;
    int width = 480, height = 360;
    int spp_min = 1, spp_max = 16;
    int threads = 0;
    bool no_video = false;
    bool quiet = false;
};

} // namespace

Run add_scenes(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand("scenes", "List the built-in scenes");
    (void)cmd;
    return [] {
        for (const std::string& name : scene::builtin_names())
            std::cout << name << "  " << scene::builtin_summary(name) << "\n";
        std::cout << "bendcard  (pips animate) " << scene::kBendcardFrames
                  << " frames of one card bending and getting beaten up\n";
        return 0;
    };
}

Run add_export(CLI::App& app) {
    auto o = std::make_shared<ExportOptions>();
    CLI::App* cmd = app.add_subcommand(
        "export", "Write a built-in seed scene as .iv, .csg and texture files into a folder");
    cmd->add_option("scene", o->scene, "A seed scene (pips scenes lists them)")
        ->required()
        ->check(CLI::IsMember(scene::seed_scene_names()));
    cmd->add_option("dir", o->dir, "Folder to write into (created if missing)")
        ->required()
        ->check(output_folder_validator());
    cmd->add_flag("-q,--quiet", o->quiet, "Print nothing on success");
    cmd->add_flag("--pov", o->pov,
                  "Write DIR/SCENE.pov for POV-Ray 3.7 and the PNG textures it reads "
                  "(DIR/textures/), from the compiled scene (docs/pov-ray.md)");
    cmd->add_option("--pov-area-size", o->pov_options.area_light_size,
                    "--pov: points along each edge of an area light")
        ->check(integer_in(2, 65))
        ->capture_default_str();
    cmd->add_option("--pov-area-adaptive", o->pov_options.area_light_adaptive,
                    "--pov: POV-Ray's adaptive level of area lights (-1: the whole grid)")
        ->check(integer_in(-1, 6))
        ->capture_default_str();
    return [o] {
        scene::Description d = scene::seed_scene(o->scene, scene::texture_dir());
        const fs::path dir(o->dir);
        make_output_folder(o->dir);
        if (o->pov) {
            const WorldInput world = scene::compile_world_input(d);
            const fs::path pov = scene::write_pov(world, dir, o->scene, o->pov_options);
            if (!o->quiet) std::cout << pov.string() << "\n";
            return 0;
        }
        localise_textures(d, dir);
        const fs::path iv = dir / (o->scene + ".iv");
        scene::save_scene(d, iv);
        if (!o->quiet) {
            std::cout << iv.string() << "\n";
            if (!d.csg_trees.empty()) std::cout << scene::csg_path_for(iv).string() << "\n";
        }
        return 0;
    };
}

Run add_animate(CLI::App& app) {
    auto o = std::make_shared<AnimateOptions>();
    CLI::App* cmd = app.add_subcommand(
        "animate", "Render the frames of the bendcard animation (and a video when ffmpeg is "
                   "installed)");
    cmd->add_option("scene", o->scene, "The animation")
        ->check(CLI::IsMember({std::string("bendcard")}))
        ->capture_default_str();
    cmd->add_option("-o,--output", o->dir, "Folder for the frames (created if missing)")
        ->required()
        ->check(output_folder_validator());
    cmd->add_option("--frames", o->frames, "Frames")
        ->check(integer_in(1, 10000))
        ->capture_default_str();
    cmd->add_option("-W,--width", o->width, "Frame width")
        ->check(integer_in(1, 16384))
        ->capture_default_str();
    cmd->add_option("-H,--height", o->height, "Frame height")
        ->check(integer_in(1, 16384))
        ->capture_default_str();
    cmd->add_option("--spp-min", o->spp_min, "Samples every pixel gets")
        ->check(power_of_4(1024))
        ->capture_default_str();
    cmd->add_option("--spp-max", o->spp_max, "Samples no pixel exceeds")
        ->check(power_of_4(1024))
        ->capture_default_str();
    cmd->add_option("-j,--threads", o->threads, "Worker threads (0: all cores)")
        ->check(integer_in(0, 1024))
        ->capture_default_str();
    cmd->add_flag("--no-video", o->no_video, "Do not make bendcard.mp4 even if ffmpeg is there");
    cmd->add_flag("-q,--quiet", o->quiet, "Print only the files written");
    return [o] {
        RenderSettings settings;
        settings.sampling.width = o->width;
        settings.sampling.height = o->height;
        settings.sampling.spp_min = o->spp_min;
        settings.sampling.spp_max = o->spp_max;
        check_spp_range(o->spp_min, o->spp_max);
        try {
            check_adaptive_settings(settings.sampling);
        } catch (const Error& e) {
            throw CLI::ValidationError("animate", e.what());
        }
        require_memory("each frame, " + render_subject(settings) + ",",
                       render_memory(settings, 1,
                                     o->threads > 0 ? o->threads : tbb::info::default_concurrency())
                           .least);
        const fs::path dir(o->dir);
        // Under mpirun: frames on demand (core/mpi/frame_farm.h); rank 0 writes them all.
        const std::shared_ptr<JobHandle> job = start_job();
        const bool root = !job || job_rank(*job) == 0;
        std::string failed;
        if (root) {
            try {
                make_output_folder(o->dir);
            } catch (const Error& e) {
                failed = e.what();
            }
        }
        if (!job && !failed.empty()) throw Error(failed);
        if (job) { // every rank learns of rank 0's failure before the frames start
            failed = job_agree(*job, failed);
            if (!failed.empty()) return root ? fail_job(*job, failed) : 1;
        }
        std::unique_ptr<tbb::global_control> limit;
        if (o->threads > 0)
            limit = std::make_unique<tbb::global_control>(
                tbb::global_control::max_allowed_parallelism, std::size_t(o->threads));
        const fs::path textures = scene::texture_dir();
        const auto render_frame = [&](int f) {
            const World world = scene::compile_scene(scene::bendcard_frame(f, o->frames, textures));
            RenderedFrame out;
            out.number = f;
            out.rank = job ? job_rank(*job) : 0;
            out.image = render(world, settings, &out.report);
            return out;
        };
        // Per rank: frames, rays, rendering time.
        struct Share {
            int frames = 0;
            double rays = 0, seconds = 0;
        };
        std::vector<Share> shares(std::size_t(job ? job_size(*job) : 1));
        const auto start = std::chrono::steady_clock::now();
        const auto write_frame = [&](RenderedFrame&& frame) {
            Share& share = shares[std::size_t(frame.rank)];
            ++share.frames;
            share.rays += double(frame.report.camera_rays + frame.report.shadow_rays +
                                 frame.report.reflection_rays + frame.report.refraction_rays);
            share.seconds += frame.report.seconds;
            char name[64];
            std::snprintf(name, sizeof name, "bendcard_%04d.png", frame.number);
            const std::string path = (dir / name).string();
            write_image(frame.image, path);
            std::cout << path << "\n";
            if (!o->quiet) {
                std::fprintf(stderr, "pips animate: frame %d/%d, %.2f s, mean %.2f spp",
                             frame.number + 1, o->frames, frame.report.seconds,
                             frame.report.mean_spp);
                if (job) std::fprintf(stderr, " (rank %d)", frame.rank);
                std::fprintf(stderr, "\n");
            }
        };
        if (job) {
            if (!root) return serve_frames(*job, render_frame) ? 0 : 1;
            try {
                farm_frames(*job, o->frames, render_frame, write_frame);
            } catch (const Error& e) {
                return fail_job(*job, e.what());
            }
        } else {
            for (int f = 0; f < o->frames; ++f) write_frame(render_frame(f));
        }
        if (!o->quiet) {
            const double wall =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            double rays = 0;
            for (const Share& share : shares) rays += share.rays;
            std::fprintf(stderr, "pips animate: %d frames in %.2f s, %.2f Mrays/s\n", o->frames,
                         wall, rays / wall * 1e-6);
            for (std::size_t r = 0; job && r < shares.size(); ++r)
                std::fprintf(stderr,
                             "pips animate: rank %zu: %d frames, %.2fM rays, %.2f Mrays/s "
                             "(%.2f s rendering)\n",
                             r, shares[r].frames, shares[r].rays * 1e-6,
                             shares[r].rays / wall * 1e-6, shares[r].seconds);
        }
        const std::string ffmpeg = o->no_video ? std::string() : find_on_path("ffmpeg");
        if (!ffmpeg.empty()) {
            const std::string video = (dir / "bendcard.mp4").string();
            const int status =
                run_program({ffmpeg, "-loglevel", "error", "-y", "-framerate", "12", "-i",
                             (dir / "bendcard_%04d.png").string(), "-pix_fmt", "yuv420p", video});
            if (status != 0) throw Error("ffmpeg failed (exit " + std::to_string(status) + ")");
            std::cout << video << "\n";
        } else if (!o->quiet && !o->no_video) {
            std::fprintf(stderr, "pips animate: ffmpeg not found, frames only\n");
        }
        return 0;
    };
}

} // namespace pips::cli
