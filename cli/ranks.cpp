#include "cli/ranks.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <unistd.h>

#include "core/error.h"
#include "scene/load.h"
#include "scene/scene_files.h"

#if PIPS_HAVE_MPI
#include <csignal>

#include "core/mpi/batch_farm.h"
#include "core/mpi/frame_farm.h"
#include "core/mpi/job.h"
#endif

namespace pips::cli {

int launcher_rank() {
    for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
        if (const char* v = std::getenv(name); v && *v) return std::atoi(v);
    return 0;
}

#if PIPS_HAVE_MPI

struct JobHandle {
    mpi::Job job;
};

namespace {

/// The launcher ends every rank with SIGTERM when one of them dies or the job is cancelled;
/// rank 0 then says so in one line (nothing has been written: outputs are written at the end,
/// each atomically) and leaves.
volatile std::sig_atomic_t error_reported = 0;

extern "C" void on_terminate(int) {
    // Rank 0 has printed why already (fail_job); the launcher ending it afterwards adds nothing.
    if (error_reported) ::_exit(1);
    static const char text[] = "pips: the MPI job is being ended by its launcher (a rank failed "
                               "or the job was cancelled); no image written\n";
    const ssize_t n = ::write(STDERR_FILENO, text, sizeof text - 1);
    (void)n;
    ::_exit(1);
}

} // namespace

std::shared_ptr<JobHandle> start_job() {
    if (!mpi::launched()) return nullptr;
    auto job = std::make_shared<JobHandle>();
    if (job->job.rank() == 0) {
        struct sigaction sa {};
        sa.sa_handler = on_terminate;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGTERM, &sa, nullptr);
    }
    return job;
}
int job_rank(const JobHandle& j) {
    return j.job.rank();
}
int job_size(const JobHandle& j) {
    return j.job.size();
}
std::string job_agree(JobHandle& j, const std::string& error) {
    return j.job.agree(error);
}

std::string check_same_settings(JobHandle& j, const std::string& fingerprint) {
    std::string first = fingerprint;
    j.job.broadcast(first);
    if (first == fingerprint) return {};
    return "its settings or build differ from rank 0's (start every rank with the same "
           "arguments, from one build): rank 0 has " +
           first + ", this rank " + fingerprint;
}

Image render_on_ranks(JobHandle& j, const World& world, const RenderSettings& settings, int threads,
                      RenderReport* report, const LevelImage& preview,
                      const SampleProgress& progress, std::vector<RankLine>& ranks,
                      std::string& farm_line) {
    RenderSettings shared = settings;
    mpi::BatchFarm farm(j.job, threads);
    shared.offload = &farm.offload();
    RenderReport mine;
    if (!report) report = &mine;
    Image image = render(world, shared, report, preview, progress);
    farm.stop();
    const mpi::FarmStats stats = farm.stats(*report);
    for (const mpi::RankStats& r : stats.ranks)
        ranks.push_back(
            {r.rank, r.host, r.threads, r.batches, r.samples, r.rays(), r.busy_seconds});
    char line[256];
    std::snprintf(line, sizeof line,
                  "%d ranks: %.2f MB of samples sent, %.2f MB of colours back; rank 0's "
                  "communication thread %.3f s (%.2f%% of the render)",
                  j.job.size(), double(stats.bytes_sent) * 1e-6,
                  double(stats.bytes_received) * 1e-6, stats.comm_seconds,
                  report && report->seconds > 0 ? 100.0 * stats.comm_seconds / report->seconds
                                                : 0.0);
    farm_line = line;
    return image;
}

bool serve(JobHandle& j, const World& world, const RenderSettings& settings, int threads) {
    return mpi::serve_batches(j.job, mpi::render_batches_with(world, settings), threads);
}

int fail_job(JobHandle&, const std::string& error) {
    std::fprintf(stderr, "pips: %s\n", error.c_str());
    std::fflush(stderr);
    error_reported = 1;
    return 1;
}

namespace {

mpi::RenderFrame as_mpi(const std::function<RenderedFrame(int)>& render) {
    return [&render](int number) {
        RenderedFrame r = render(number);
        return mpi::Frame{r.number, r.rank, std::move(r.image), std::move(r.report)};
    };
}

} // namespace

void farm_frames(JobHandle& j, int frames, const std::function<RenderedFrame(int)>& render,
                 const std::function<void(RenderedFrame&&)>& done) {
    mpi::farm_frames(j.job, frames, as_mpi(render), [&](mpi::Frame&& f) {
        done(RenderedFrame{f.number, f.rank, std::move(f.image), std::move(f.report)});
    });
}

bool serve_frames(JobHandle& j, const std::function<RenderedFrame(int)>& render) {
    return mpi::serve_frames(j.job, as_mpi(render));
}

World broadcast_scene(JobHandle& j, const std::string& path, const scene::WarningSink& warn,
                      const scene::CompileOptions& options) {
    std::string bytes, error;
    scene::Description d;
    if (j.job.rank() == 0) {
        try {
            bytes = scene::pack_scene_files(scene::read_scene_files(path, warn, &d));
        } catch (const Error& e) {
            error = e.what();
        }
        std::string status = error.empty() ? "ok" : "failed";
        j.job.broadcast(status);
        if (!error.empty()) throw Error(error);
        j.job.broadcast(bytes);
        return scene::compile_scene(d, warn, nullptr, options);
    }
    std::string status;
    j.job.broadcast(status);
    if (status != "ok") throw Error("rank 0 could not read the scene");
    j.job.broadcast(bytes);
    // The textures go to a folder of this process's own, removed once compiled (the world holds
    // them decoded).
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("pips-scene-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    struct Remove {
        std::filesystem::path dir;
        ~Remove() {
            std::error_code ec;
            std::filesystem::remove_all(dir, ec);
        }
    } remove{dir};
    return scene::compile_scene(
        scene::load_scene_files(scene::unpack_scene_files(bytes), dir, warn), warn, nullptr,
        options);
}

#else

struct JobHandle {};

std::shared_ptr<JobHandle> start_job() {
    return nullptr;
}
int job_rank(const JobHandle&) {
    return 0;
}
int job_size(const JobHandle&) {
    return 1;
}
std::string job_agree(JobHandle&, const std::string& error) {
    return error;
}
std::string check_same_settings(JobHandle&, const std::string&) {
    return {};
}
Image render_on_ranks(JobHandle&, const World& world, const RenderSettings& settings, int,
                      RenderReport* report, const LevelImage& preview,
                      const SampleProgress& progress, std::vector<RankLine>&, std::string&) {
    return render(world, settings, report, preview, progress);
}
bool serve(JobHandle&, const World&, const RenderSettings&, int) {
    return true;
}
World broadcast_scene(JobHandle&, const std::string& path, const scene::WarningSink& warn,
                      const scene::CompileOptions& options) {
    return scene::compile_scene(scene::load_scene(path, {}, warn), warn, nullptr, options);
}
int fail_job(JobHandle&, const std::string& error) {
    std::fprintf(stderr, "pips: %s\n", error.c_str());
    return 1;
}
void farm_frames(JobHandle&, int, const std::function<RenderedFrame(int)>&,
                 const std::function<void(RenderedFrame&&)>&) {}
bool serve_frames(JobHandle&, const std::function<RenderedFrame(int)>&) {
    return true;
}

#endif

} // namespace pips::cli
