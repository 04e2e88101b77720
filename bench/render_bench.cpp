// Whole-frame renders: the built-in test scene with the Whitted and the adaptive renderer, and
// every seed scene with the adaptive renderer at fixed settings (320x240, 1-16 samples per pixel),
// 1 and 2 threads. Each render is checked before timing: bit-identical for both thread counts,
// and not blank.

#include <cstring>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "core/render/render.h"
#include "core/render/whitted.h"
#include "scene/builtin.h"
#include "scene/seed_scenes.h"

namespace {

pips::WhittedSettings bench_settings() {
    pips::WhittedSettings s;
    s.width = 320;
    s.height = 240;
    s.samples_per_side = 1;
    return s;
}

bool same_image(const pips::Image& a, const pips::Image& b) {
    return a.rgb.size() == b.rgb.size() &&
           std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)) == 0;
}

void BM_whitted_render(benchmark::State& state) {
    const int threads = int(state.range(0));
    const pips::World world = pips::scene::builtin_scene("test");
    const auto settings = bench_settings();
    pips::Image reference;
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        reference = pips::render_whitted(world, settings);
    }
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    const pips::Image check = pips::render_whitted(world, settings);
    const float* centre = check.pixel(settings.width / 2, settings.height / 2);
    if (!same_image(reference, check) || centre[0] + centre[1] + centre[2] <= 0.0f) {
        state.SkipWithError("render differs between thread counts or is blank");
        return;
    }
    pips::RenderStats stats;
    for (auto _ : state) {
        pips::Image image = pips::render_whitted(world, settings, &stats);
        benchmark::DoNotOptimize(image.rgb.data());
    }
    const double rays = double(stats.camera_rays + stats.shadow_rays + stats.reflection_rays);
    state.counters["rays_per_frame"] = rays;
    state.counters["rays/s"] =
        benchmark::Counter(rays * double(state.iterations()), benchmark::Counter::kIsRate);
}

/// The adaptive renderer on a whole 320x240 frame of a built-in scene (range: threads), default
/// thresholds, seed 0, 1 to spp_max samples per pixel. With must_refine the check also asks that
/// some pixel reached spp_max and the centre pixel is not black.
void render_frames(benchmark::State& state, const std::string& name, int spp_max,
                   bool must_refine) {
    const int threads = int(state.range(0));
    const pips::World world = pips::scene::builtin_scene(name);
    pips::RenderSettings settings;
    settings.sampling.width = 320;
    settings.sampling.height = 240;
    settings.sampling.spp_max = spp_max;
    pips::Image reference;
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        reference = pips::render(world, settings);
    }
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    pips::RenderReport report;
    const pips::Image check = pips::render(world, settings, &report);
    double sum = 0;
    for (float v : check.rgb) sum += v;
    const float* centre = check.pixel(settings.sampling.width / 2, settings.sampling.height / 2);
    const bool refined = report.max_spp == std::uint32_t(spp_max) && report.mean_spp > 1.0 &&
                         centre[0] + centre[1] + centre[2] > 0.0f;
    if (!same_image(reference, check) || sum <= 0.0 || (must_refine && !refined)) {
        state.SkipWithError("render differs between thread counts, is blank, or did not refine");
        return;
    }
    for (auto _ : state) {
        pips::Image image = pips::render(world, settings, &report);
        benchmark::DoNotOptimize(image.rgb.data());
    }
    const double rays = double(report.camera_rays + report.shadow_rays + report.reflection_rays +
                               report.refraction_rays);
    state.counters["rays_per_frame"] = rays;
    state.counters["mean_spp"] = report.mean_spp;
    state.counters["rays_per_second"] =
        benchmark::Counter(rays * double(state.iterations()), benchmark::Counter::kIsRate);
}

/// The test scene, 1-64 spp.
void BM_adaptive_render(benchmark::State& state) {
    render_frames(state, "test", 64, true);
}

/// A seed scene at 1-16 samples per pixel.
void BM_seed_render(benchmark::State& state, const std::string& name) {
    render_frames(state, name, 16, false);
}

const bool seed_renders_registered = [] {
    for (const std::string& name : pips::scene::seed_scene_names())
        benchmark::RegisterBenchmark(("render/adaptive/" + name + "/threads").c_str(),
                                     BM_seed_render, name)
            ->Arg(1)
            ->Arg(2)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
    return true;
}();

} // namespace

BENCHMARK(BM_adaptive_render)
    ->Name("render/adaptive/test/threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK(BM_whitted_render)
    ->Name("render/whitted/test/threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
