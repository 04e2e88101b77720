// Strong scaling across MPI ranks: a fixed still (each seed card scene, 640x480, 1-64 samples per
// pixel, the renderer's defaults) rendered by every rank of the job with mpi::BatchFarm, as
// `mpirun pips render` does. Run it under mpirun with ranks x threads = cores
// (scripts/mpi_scaling runs 1x1, 1x2 and 2x1 on this machine; docs/mpi.md has a Slurm
// example). Rank 0 runs Google Benchmark; the others serve each render it starts.
//
// Checked before timing: the image across the ranks equals rank 0's single-process render bit
// for bit, and every rank shaded some of it. Counters: rays per second, each rank's share and
// busy time, the bytes rank 0 sent and received, and the overhead of distributing: rank 0's
// communication thread's time and the threads' idle time, each as a fraction of the render.

#include <cstring>
#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include "core/mpi/batch_farm.h"
#include "core/mpi/job.h"
#include "scene/builtin.h"

namespace {

const char* const kScenes[] = {"houseofcards", "twocards", "spread", "jack-die"};

pips::RenderSettings still_settings() {
    pips::RenderSettings s;
    s.sampling.width = 640;
    s.sampling.height = 480;
    s.sampling.spp_min = 1;
    s.sampling.spp_max = 64;
    return s;
}

int threads_here() {
    return tbb::info::default_concurrency();
}

const pips::World& world_of(const std::string& scene) {
    static std::map<std::string, std::unique_ptr<pips::World>> worlds;
    auto& w = worlds[scene];
    if (!w) w = std::make_unique<pips::World>(pips::scene::builtin_scene(scene));
    return *w;
}

pips::mpi::Job* job = nullptr;

/// Rank 0: tells the others which scene to serve next ("" ends the job).
void announce(std::string scene) {
    job->broadcast(scene);
}

pips::Image render_across(const pips::World& world, const pips::RenderSettings& settings,
                          pips::RenderReport& report, pips::mpi::FarmStats& stats) {
    pips::RenderSettings shared = settings;
    pips::mpi::BatchFarm farm(*job, threads_here());
    shared.offload = &farm.offload();
    tbb::task_arena arena(threads_here());
    pips::Image image = arena.execute([&] { return pips::render(world, shared, &report); });
    farm.stop();
    stats = farm.stats(report);
    return image;
}

void BM_mpi_still(benchmark::State& state, const std::string& scene) {
    const pips::World& world = world_of(scene);
    const pips::RenderSettings settings = still_settings();
    pips::RenderReport report;
    pips::mpi::FarmStats stats;
    static std::map<std::string, std::string> verdicts; // checked once per scene and process
    if (!verdicts.count(scene)) {
        const pips::Image alone = pips::render(world, settings);
        announce(scene);
        const pips::Image across = render_across(world, settings, report, stats);
        bool everyone = true;
        for (const auto& r : stats.ranks) everyone &= r.batches > 0;
        std::string& v = verdicts[scene];
        if (across.rgb.size() != alone.rgb.size() ||
            std::memcmp(across.rgb.data(), alone.rgb.data(), alone.rgb.size() * sizeof(float)))
            v = "the image across the ranks differs from the single-process one";
        else if (!everyone)
            v = "a rank shaded nothing";
    }
    if (!verdicts[scene].empty()) {
        state.SkipWithError(verdicts[scene].c_str());
        return;
    }
    double seconds = 0, comm = 0, idle = 0, bytes = 0;
    std::vector<double> share(stats.ranks.size(), 0.0);
    for (auto _ : state) {
        announce(scene);
        const auto start = std::chrono::steady_clock::now();
        pips::Image image = render_across(world, settings, report, stats);
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        benchmark::DoNotOptimize(image.rgb.data());
        state.SetIterationTime(t);
        seconds += t;
        comm += stats.comm_seconds;
        double busy = 0, capacity = 0, rays = 0;
        for (const auto& r : stats.ranks)
            busy += r.busy_seconds, capacity += t * r.threads, rays += double(r.rays());
        idle += capacity > 0 ? (1.0 - busy / capacity) * t : 0.0;
        bytes += double(stats.bytes_sent + stats.bytes_received);
        for (std::size_t k = 0; k < share.size(); ++k)
            share[k] += double(stats.ranks[k].rays()) / rays;
    }
    const double n = double(state.iterations());
    const double rays = double(report.camera_rays + report.shadow_rays + report.reflection_rays +
                               report.refraction_rays);
    state.counters["ranks"] = double(job->size());
    state.counters["threads_per_rank"] = double(threads_here());
    state.counters["rays/s"] = benchmark::Counter(rays * n, benchmark::Counter::kIsRate);
    state.counters["comm_fraction"] = comm / seconds;
    state.counters["idle_fraction"] = idle / seconds;
    state.counters["MB_per_render"] = bytes / n * 1e-6;
    for (std::size_t k = 0; k < share.size() && share.size() > 1; ++k)
        state.counters["rank" + std::to_string(k) + "_share"] = share[k] / n;
}

} // namespace

int main(int argc, char** argv) {
    pips::mpi::Job the_job;
    job = &the_job;
    if (job->rank() != 0) {
        // Serve until rank 0 announces the end; the thread count is this rank's own.
        for (;;) {
            std::string scene;
            job->broadcast(scene);
            if (scene.empty()) return 0;
            const pips::RenderSettings settings = still_settings();
            if (!pips::mpi::serve_batches(*job,
                                          pips::mpi::render_batches_with(world_of(scene), settings),
                                          threads_here()))
                return 1;
        }
    }
    for (const char* scene : kScenes)
        benchmark::RegisterBenchmark(("mpi/" + std::string(scene) + "/still").c_str(),
                                     [scene](benchmark::State& s) { BM_mpi_still(s, scene); })
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond)
            ->Iterations(2);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    announce("");
    return 0;
}
