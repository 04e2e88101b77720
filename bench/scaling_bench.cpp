// Scaling: how build and trace cost grow with the work (scripts/scaling_report fits the slopes).
//
// scaling/tess/<triangles>/...: the card pile (bench/card_pile.h) tessellated from 25 x 30 to
// 490 x 588 cells per card, about twice the triangles per step (10,502 to 4,033,682), always the
// same pile seen by the same camera:
//   build/{pips,embree}                  BVH build on every core, as build_bench does;
//   primary/{pipsK,embree16}             closest hit, 512 x 384 camera rays, one thread;
//   shadow/{pipsK,embree16}              any hit, the shadow rays of those hits, one thread;
//   incoherent/{pips1,embree1}           closest hit, 2^16 rays of random origin and direction
//                                        in the cards' bounds, one thread.
// One pile (and its structures, rays and reference results) is alive at a time: the benchmarks
// of a size run one after another (do not interleave them randomly) and the pile of the previous
// size is freed when the next is first asked for.
//
// Before a kernel is timed its results over the whole ray set are compared with pips'
// single-ray scalar reference (Geometry::intersect1 / occluded1), as trace_bench does: pips'
// packet kernel must find exactly the reference's hit count and the same primitive (or the same
// occlusion answer) on at least 99.99% of the rays; Embree, whose triangle test is not
// watertight, must come within 0.01% of the hit count; both within a relative 1e-4 of the sum of
// hit distances over rays both hit. Builds are checked for all triangles and the input's bounds.
//
// scaling/image/<W>x<H>/render: a whole adaptive frame of the seed scene houseofcards at 1 to 4
// samples per pixel (default thresholds, seed 0) with two threads, from 256 x 192 to
// 2048 x 1536; checked not blank before timing.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "bench/bvh_config.h"
#include "bench/card_pile.h"
#include "bench/embree_baseline.h"
#include "bench/ray_sets.h"
#include "bench/trace_check.h"
#include "core/render/render.h"
#include "scene/builtin.h"

namespace pips::bench {

namespace {

/// Cells per card side of the sweep: 5:6 as the seed's 25 x 30, each side about sqrt(2) times
/// the last (the last step 1.5x in triangles, to stop near 4M).
struct Cells {
    int x, y;
};
constexpr Cells kSweep[] = {{25, 30},   {35, 42},   {50, 60},   {70, 84},   {100, 120},
                            {140, 168}, {200, 240}, {280, 336}, {400, 480}, {490, 588}};

constexpr int kRaysWidth = 512, kRaysHeight = 384;
constexpr std::size_t kIncoherent = std::size_t(1) << 16;

std::size_t triangles_of(Cells c) {
    return std::size_t(kCardCount) * 2 * std::size_t(c.x) * std::size_t(c.y) + 2;
}

enum class RaySet { primary, shadow, incoherent };

const char* name_of(RaySet set) {
    return set == RaySet::primary ? "primary" : set == RaySet::shadow ? "shadow" : "incoherent";
}
bool any_hit(RaySet set) {
    return set == RaySet::shadow;
}

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
}

/// One size of the sweep: the pile, and on first trace benchmark the structures, ray sets,
/// reference results and the verdicts of the kernels checked so far.
struct SweepScene {
    Cells cells;
    CardPile pile;
    bool traced = false;
    Geometry geometry;
    double pips_build_ms = 0;
#if defined(PIPS_HAVE_EMBREE)
    std::unique_ptr<EmbreeScene> embree;
    double embree_build_ms = 0;
#endif
    RayStream rays[3];
    std::unique_ptr<Results> reference[3];
    std::vector<std::pair<std::string, Verdict>> verdicts;

    explicit SweepScene(Cells c) : cells(c), pile(card_pile(c.x, c.y)) {}
};

void prepare_trace(SweepScene& s) {
    if (s.traced) return;
    const CardPile& pile = s.pile;
    auto start = std::chrono::steady_clock::now();
    s.geometry = Geometry::build(pile.input, bvh_config());
    s.pips_build_ms = ms_since(start);
#if defined(PIPS_HAVE_EMBREE)
    start = std::chrono::steady_clock::now();
    s.embree = std::make_unique<EmbreeScene>(pile.input.triangles);
    s.embree_build_ms = ms_since(start);
#endif
    auto& primary = s.rays[int(RaySet::primary)];
    auto& incoherent = s.rays[int(RaySet::incoherent)];
    primary = primary_rays(pile.camera, kRaysWidth, kRaysHeight);
    incoherent = incoherent_rays(pile.card_bounds, kIncoherent, kIncoherentSeed);
    s.reference[int(RaySet::primary)] = reference_results(s.geometry, primary, false);
    s.reference[int(RaySet::incoherent)] = reference_results(s.geometry, incoherent, false);
    s.rays[int(RaySet::shadow)] =
        shadow_rays(primary, s.reference[int(RaySet::primary)]->hits, pile.input, pile.light);
    s.reference[int(RaySet::shadow)] =
        reference_results(s.geometry, s.rays[int(RaySet::shadow)], true);
    s.traced = true;
}

std::mutex scene_mutex;
std::unique_ptr<SweepScene> current_scene; // the one size alive

/// The scene of that size (with its trace data if trace), freeing any other size first.
SweepScene& sweep_scene(Cells c, bool trace) {
    const std::lock_guard lock(scene_mutex);
    if (!current_scene || current_scene->cells.x != c.x || current_scene->cells.y != c.y) {
        current_scene.reset();
        current_scene = std::make_unique<SweepScene>(c);
    }
    if (trace) prepare_trace(*current_scene);
    return *current_scene;
}

void free_sweep_scene() {
    const std::lock_guard lock(scene_mutex);
    current_scene.reset();
}

#if defined(PIPS_HAVE_EMBREE)
Coherence coherence_of(RaySet set) {
    return set == RaySet::incoherent ? Coherence::incoherent : Coherence::coherent;
}
#endif

void trace(const SweepScene& s, RaySet set, Kernel kernel, Results& out) {
    const RayStream& rays = s.rays[int(set)];
    const bool any = any_hit(set);
    const std::size_t padded = rays.padded_size();
    switch (kernel) {
    case Kernel::pips1:
        for (std::size_t i = 0; i < rays.size(); ++i) {
            if (any)
                out.occluded[i] = s.geometry.occluded1(rays.ray(i));
            else
                out.hits.store(i, s.geometry.intersect1(rays.ray(i)));
        }
        return;
    case Kernel::pipsK:
        for (std::size_t p = 0; p < padded; p += W) {
            const vbool<W> active = rays.active<W>(p);
            if (none(active)) continue;
            if (any) {
                const std::uint32_t bits =
                    movemask(s.geometry.occluded<W>(rays.packet<W>(p), active));
                for (int l = 0; l < W; ++l) out.occluded[p + l] = (bits >> l) & 1u;
            } else {
                out.hits.store<W>(p, s.geometry.intersect<W>(rays.packet<W>(p), active));
            }
        }
        return;
    case Kernel::embree1:
    case Kernel::embree16:
#if defined(PIPS_HAVE_EMBREE)
        if (kernel == Kernel::embree1) {
            if (any)
                s.embree->occluded1(rays, 0, padded, out.occluded, coherence_of(set));
            else
                s.embree->intersect1(rays, 0, padded, out.hits, coherence_of(set));
        } else {
            if (any)
                s.embree->occluded16(rays, 0, padded, out.occluded, coherence_of(set));
            else
                s.embree->intersect16(rays, 0, padded, out.hits, coherence_of(set));
        }
#endif
        return;
    }
}

const Verdict& verdict(SweepScene& s, RaySet set, Kernel kernel) {
    const std::string key = std::string(name_of(set)) + "/" + name_of(kernel);
    for (const auto& [k, v] : s.verdicts)
        if (k == key) return v;
    const RayStream& rays = s.rays[int(set)];
    Results got(rays.padded_size());
    trace(s, set, kernel, got);
    s.verdicts.emplace_back(
        key, compare(got, *s.reference[int(set)], rays.size(), any_hit(set), !is_embree(kernel)));
    return s.verdicts.back().second;
}

void build_benchmark(benchmark::State& state, Cells cells, bool embree) {
    const SweepScene* s = nullptr;
    try {
        s = &sweep_scene(cells, false);
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    const GeometryInput& input = s->pile.input;
    double build_ms = 0; // summed over the iterations
    if (!embree) {
        bvh::BuildReport report;
        {
            const Geometry check = Geometry::build(input, bvh_config(), &report);
            if (check.triangle_count() != input.triangles.size() ||
                !bounds_match(check.bounds(), triangle_bounds(input)) || report.leaves == 0) {
                state.SkipWithError("Geometry::build lost triangles or bounds");
                return;
            }
        }
        Geometry geometry;
        for (auto _ : state) {
            const auto start = std::chrono::steady_clock::now();
            geometry = Geometry::build(input, bvh_config());
            build_ms += ms_since(start);
            state.PauseTiming(); // the tree's destruction is not part of the build
            geometry = Geometry();
            state.ResumeTiming();
        }
        state.counters["sah_cost"] = report.sah_cost;
        state.counters["depth"] = report.depth;
        state.counters["duplicates"] = double(report.duplicates);
    } else {
#if defined(PIPS_HAVE_EMBREE)
        try {
            const EmbreeScene check(input.triangles);
            if (!bounds_match(check.bounds(), triangle_bounds(input))) {
                state.SkipWithError("Embree's scene bounds differ from the input's");
                return;
            }
        } catch (const std::exception& e) {
            state.SkipWithError(e.what());
            return;
        }
        std::unique_ptr<EmbreeScene> scene;
        for (auto _ : state) {
            const auto start = std::chrono::steady_clock::now();
            scene = std::make_unique<EmbreeScene>(input.triangles);
            build_ms += ms_since(start);
            state.PauseTiming();
            scene.reset();
            state.ResumeTiming();
        }
#endif
    }
    state.counters["triangles"] = double(input.triangles.size());
    // The mean wall-clock time of one build, in milliseconds (what the benchmark's time says).
    state.counters["build_ms"] =
        build_ms / double(std::max<benchmark::IterationCount>(1, state.iterations()));
}

void trace_benchmark(benchmark::State& state, Cells cells, RaySet set, Kernel kernel) {
    SweepScene* s = nullptr;
    const Verdict* v = nullptr;
    try {
        s = &sweep_scene(cells, true);
        v = &verdict(*s, set, kernel);
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    if (!v->error.empty()) {
        state.SkipWithError(v->error.c_str());
        return;
    }
    const RayStream& rays = s->rays[int(set)];
    Results out(rays.padded_size());
    for (auto _ : state) {
        trace(*s, set, kernel, out);
        benchmark::ClobberMemory();
    }
    state.counters["rays_per_second"] = benchmark::Counter(
        double(rays.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["triangles"] = double(s->pile.input.triangles.size());
    state.counters["rays"] = double(rays.size());
    state.counters["hits"] = v->hits;
    state.counters["hit_mismatches"] = v->hit_mismatches;
    state.counters["prim_mismatches"] = v->prim_mismatches;
    // The one build of the structure traced (every core), not a median.
#if defined(PIPS_HAVE_EMBREE)
    state.counters["build_ms"] = is_embree(kernel) ? s->embree_build_ms : s->pips_build_ms;
#else
    state.counters["build_ms"] = s->pips_build_ms;
#endif
}

const World& houseofcards() {
    static const World world = scene::builtin_scene("houseofcards");
    return world;
}

constexpr int kRenderThreads = 2;

void image_benchmark(benchmark::State& state, int width, int height) {
    free_sweep_scene(); // the tessellation sweep is over: give its memory back
    RenderSettings settings;
    settings.sampling.width = width;
    settings.sampling.height = height;
    settings.sampling.spp_min = 1;
    settings.sampling.spp_max = 4;
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              std::size_t(kRenderThreads));
    RenderReport report;
    // Checked once per size (on its first repetition): a frame is long at the larger sizes.
    static std::mutex checked_mutex;
    static std::vector<int> checked;
    bool known_good;
    {
        const std::lock_guard lock(checked_mutex);
        known_good = std::find(checked.begin(), checked.end(), width) != checked.end();
    }
    if (!known_good) {
        try {
            const Image check = render(houseofcards(), settings, &report);
            double sum = 0;
            std::size_t lit = 0;
            for (std::size_t i = 0; i + 2 < check.rgb.size(); i += 3) {
                const float p = check.rgb[i] + check.rgb[i + 1] + check.rgb[i + 2];
                sum += p, lit += p > 0.0f;
            }
            if (!(sum > 0.0) || lit < std::size_t(width) * std::size_t(height) / 10 ||
                report.camera_rays < std::uint64_t(width) * std::uint64_t(height)) {
                state.SkipWithError("render is blank (fewer than 10% of the pixels lit)");
                return;
            }
            const std::lock_guard lock(checked_mutex);
            checked.push_back(width);
        } catch (const std::exception& e) {
            state.SkipWithError(e.what());
            return;
        }
    }
    for (auto _ : state) {
        Image image = render(houseofcards(), settings, &report);
        benchmark::DoNotOptimize(image.rgb.data());
    }
    const double rays = double(report.camera_rays + report.shadow_rays + report.reflection_rays +
                               report.refraction_rays);
    state.counters["pixels"] = double(width) * double(height);
    state.counters["threads"] = kRenderThreads;
    state.counters["rays_per_frame"] = rays;
    state.counters["mean_spp"] = report.mean_spp;
    state.counters["rays_per_second"] =
        benchmark::Counter(rays * double(state.iterations()), benchmark::Counter::kIsRate);
}

bool register_scaling_benchmarks() {
#if defined(PIPS_HAVE_EMBREE)
    constexpr bool kEmbree = true;
#else
    constexpr bool kEmbree = false;
#endif
    struct Trace {
        RaySet set;
        Kernel kernel;
    };
    constexpr Trace kTraces[] = {
        {RaySet::primary, Kernel::pipsK},    {RaySet::primary, Kernel::embree16},
        {RaySet::shadow, Kernel::pipsK},     {RaySet::shadow, Kernel::embree16},
        {RaySet::incoherent, Kernel::pips1}, {RaySet::incoherent, Kernel::embree1},
    };
    for (const Cells& cells : kSweep) {
        const std::string prefix = "scaling/tess/" + std::to_string(triangles_of(cells)) + "/";
        for (bool embree : {false, true}) {
            if (embree && !kEmbree) continue;
            benchmark::RegisterBenchmark((prefix + "build/" + (embree ? "embree" : "pips")).c_str(),
                                         build_benchmark, cells, embree)
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
        }
        for (const Trace& t : kTraces) {
            if (is_embree(t.kernel) && !kEmbree) continue;
            benchmark::RegisterBenchmark(
                (prefix + name_of(t.set) + "/" + name_of(t.kernel)).c_str(), trace_benchmark, cells,
                t.set, t.kernel)
                ->Threads(1)
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
        }
    }
    constexpr int kSizes[][2] = {{256, 192}, {512, 384}, {1024, 768}, {2048, 1536}};
    for (const auto& size : kSizes) {
        auto* b = benchmark::RegisterBenchmark(("scaling/image/" + std::to_string(size[0]) + "x" +
                                                std::to_string(size[1]) + "/render")
                                                   .c_str(),
                                               image_benchmark, size[0], size[1])
                      ->UseRealTime()
                      ->Unit(benchmark::kMillisecond);
        if (size[0] >= 1024) b->Iterations(1); // a frame is long enough to time alone
    }
    return true;
}

[[maybe_unused]] const bool registered = register_scaling_benchmarks();

} // namespace

} // namespace pips::bench
