// The seed scenes' own rays: scene/<scene>/<rays>/<kernel>. Each scene is rendered once (320x240,
// 1-16 samples per pixel, default thresholds, one thread, so the log is the same every run) with
// a RayLog, which keeps every stream the renderer traced: camera rays (closest hit), shadow rays
// to point and area lights (any hit) and mirror and refraction rays (closest hit), up to 2^20
// rays of each kind. The streams are replayed through pips' single-ray kernels (pips1), its
// whole-stream packet entry points (pipsK, stream by stream, exactly as the renderer calls
// them), and Embree's rtcIntersect1/16 and rtcOccluded1/16 on the same primitives and the same
// 16-ray packets: triangles as Embree triangles, every other primitive (the card corners and the
// dice are CSG trees) as an Embree user geometry that runs pips' own code for it
// (bench/embree_baseline.h), so both sides share the shape code and differ in BVH traversal and
// triangle tests. 1 and 2 threads, each taking whole streams, about an equal share of the rays.
//
// scene/<scene>/build/{pips,embree} times the acceleration structures' builds, every core.
//
// Checked before timing, as the card-pile trace benchmarks are (bench/trace_check.h): pips'
// kernels against the scalar reference exactly, Embree to 0.01% of the hit count.

#include "bench/scene_bench.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "bench/bvh_config.h"
#include "bench/embree_baseline.h"
#include "bench/pinned_thread.h"
#include "bench/trace_check.h"
#include "core/render/ray_log.h"
#include "core/render/render.h"
#include "scene/card_textures.h"
#include "scene/compile.h"
#include "scene/seed_scenes.h"

namespace pips::bench {

namespace {

enum class Rays { camera, shadow, secondary };
constexpr Rays kRays[] = {Rays::camera, Rays::shadow, Rays::secondary};
const char* name_of(Rays r) {
    return r == Rays::camera ? "camera" : r == Rays::shadow ? "shadow" : "secondary";
}
bool any_hit(Rays r) {
    return r == Rays::shadow;
}

constexpr std::size_t kLogLimit = std::size_t(1) << 20;
constexpr int kWidth = 320, kHeight = 240, kSppMax = 16;

/// The streams of one kind as recorded, and back to back in one stream, each starting at a
/// multiple of 16 (so every 16-ray packet holds the lanes a packet of the renderer's stream
/// held); the gaps are padding rays with live = 0.
struct Replay {
    std::vector<RayStream> streams;
    std::vector<std::size_t> offset; ///< where each stream starts in rays
    RayStream rays;
    std::vector<std::uint8_t> live;
    std::size_t count = 0; ///< live rays
};

Replay concatenate(const std::vector<RayStream>& streams) {
    Replay r;
    r.streams = streams;
    std::size_t total = 0;
    for (const RayStream& s : streams) total += (s.size() + 15) / 16 * 16;
    r.rays.reserve(total);
    r.live.reserve(total);
    const Ray padding{{0, 0, 0}, {0, 0, 1}, 1.0f, 0.0f};
    for (const RayStream& s : streams) {
        while (r.rays.size() % 16 != 0) r.rays.push(padding), r.live.push_back(0);
        r.offset.push_back(r.rays.size());
        for (std::size_t i = 0; i < s.size(); ++i) r.rays.push(s.ray(i)), r.live.push_back(1);
        r.count += s.size();
    }
    r.live.resize(r.rays.padded_size(), 0);
    return r;
}

struct SceneData {
    GeometryInput input; ///< what the build benchmarks build
    World world;
    std::unique_ptr<EmbreeScene> embree;
    Replay replay[3];
    std::unique_ptr<Results> reference[3];
    double render_rays = 0; ///< all rays of the recorded frame
};

std::unique_ptr<SceneData> make_scene(const std::string& name) {
    auto s = std::make_unique<SceneData>();
    WorldInput wi = scene::compile_world_input(scene::seed_scene(name, scene::texture_dir()));
    s->input = wi.geometry;
    // The world's BVH with the benchmark's settings (--spatial-splits): the same answers, so
    // the same recorded rays, either way.
    s->world = build_world(std::move(wi), bvh_config());
#if defined(PIPS_HAVE_EMBREE)
    s->embree = std::make_unique<EmbreeScene>(s->input);
#endif
    RayLog log(kLogLimit);
    RenderSettings settings;
    settings.sampling.width = kWidth;
    settings.sampling.height = kHeight;
    settings.sampling.spp_max = kSppMax;
    settings.ray_log = &log;
    RenderReport report;
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        (void)render(s->world, settings, &report);
    }
    s->render_rays = double(report.camera_rays + report.shadow_rays + report.reflection_rays +
                            report.refraction_rays);
    const RayLog::Kind kinds[] = {RayLog::Kind::camera, RayLog::Kind::shadow,
                                  RayLog::Kind::secondary};
    for (int k = 0; k < 3; ++k) {
        s->replay[k] = concatenate(log.streams(kinds[k]));
        s->reference[k] = reference_results(s->world.geometry, s->replay[k].rays, any_hit(kRays[k]),
                                            s->replay[k].live.data());
    }
    return s;
}

/// The scene's data, made on first use (the first caller builds while others wait) and kept.
const SceneData& scene_data(const std::string& name) {
    static std::mutex mutex;
    static std::map<std::string, std::unique_ptr<SceneData>> scenes;
    const std::lock_guard lock(mutex);
    auto it = scenes.find(name);
    if (it == scenes.end()) it = scenes.emplace(name, make_scene(name)).first;
    return *it->second;
}

/// Per thread: the results of one stream, before they are copied into place.
struct StreamResults {
    HitStream hits;
    std::vector<std::uint8_t> occluded;
};

/// Runs the kernel over replay streams [s0, s1) into out: pips1 and the Embree kernels over the
/// concatenated rays, pipsK through Geometry's whole-stream entry points, stream by stream, as
/// the renderer calls them (so a stream of mixed octants is regrouped as it is there). pips'
/// kernels count into stats when it is not null.
void trace(const SceneData& s, Rays set, Kernel kernel, std::size_t s0, std::size_t s1,
           Results& out, StreamResults& scratch, bvh::TraversalStats* stats = nullptr) {
    const Replay& r = s.replay[int(set)];
    const RayStream& rays = r.rays;
    const std::uint8_t* live = r.live.data();
    const bool any = any_hit(set);
    if (s0 >= s1) return;
    const std::size_t first = r.offset[s0];
    const std::size_t last = s1 < r.offset.size() ? r.offset[s1] : rays.padded_size();
    switch (kernel) {
    case Kernel::pips1:
        for (std::size_t i = first; i < std::min(last, rays.size()); ++i) {
            if (!live[i]) continue;
            if (any)
                out.occluded[i] = s.world.geometry.occluded1(rays.ray(i), stats);
            else
                out.hits.store(i, s.world.geometry.intersect1(rays.ray(i), stats));
        }
        return;
    case Kernel::pipsK:
        for (std::size_t k = s0; k < s1; ++k) {
            const RayStream& stream = r.streams[k];
            const std::size_t o = r.offset[k], n = stream.size();
            if (any) {
                s.world.geometry.occluded(stream, scratch.occluded, stats);
                std::copy_n(scratch.occluded.begin(), n, out.occluded.begin() + std::ptrdiff_t(o));
            } else {
                HitStream& h = scratch.hits;
                s.world.geometry.intersect(stream, h, stats);
                HitStream& d = out.hits;
                const auto at = std::ptrdiff_t(o);
                std::copy_n(h.t.begin(), n, d.t.begin() + at);
                std::copy_n(h.u.begin(), n, d.u.begin() + at);
                std::copy_n(h.v.begin(), n, d.v.begin() + at);
                std::copy_n(h.ngx.begin(), n, d.ngx.begin() + at);
                std::copy_n(h.ngy.begin(), n, d.ngy.begin() + at);
                std::copy_n(h.ngz.begin(), n, d.ngz.begin() + at);
                std::copy_n(h.prim.begin(), n, d.prim.begin() + at);
                std::copy_n(h.kind.begin(), n, d.kind.begin() + at);
            }
        }
        return;
    case Kernel::embree1:
    case Kernel::embree16:
#if defined(PIPS_HAVE_EMBREE)
    {
        const Coherence c = set == Rays::secondary ? Coherence::incoherent : Coherence::coherent;
        if (kernel == Kernel::embree1) {
            if (any)
                s.embree->occluded1(rays, first, last, out.occluded, c, live);
            else
                s.embree->intersect1(rays, first, last, out.hits, c, live);
        } else {
            if (any)
                s.embree->occluded16(rays, first, last, out.occluded, c, live);
            else
                s.embree->intersect16(rays, first, last, out.hits, c, live);
        }
    }
#endif
        return;
    }
}

const Verdict& verdict(const std::string& name, Rays set, Kernel kernel) {
    static std::mutex mutex;
    static std::map<std::string, Verdict> verdicts;
    const SceneData& s = scene_data(name);
    const std::string key = name + "/" + name_of(set) + "/" + name_of(kernel);
    const std::lock_guard lock(mutex);
    if (auto it = verdicts.find(key); it != verdicts.end()) return it->second;
    const Replay& r = s.replay[int(set)];
    Results got(r.rays.padded_size());
    StreamResults scratch;
    bvh::TraversalStats stats;
    trace(s, set, kernel, 0, r.streams.size(), got, scratch, is_embree(kernel) ? nullptr : &stats);
    Verdict& v = verdicts[key] = compare(got, *s.reference[int(set)], r.rays.size(), any_hit(set),
                                         !is_embree(kernel), r.live.data());
    v.stats = stats;
    if (v.error.empty() && r.count == 0)
        v.error = name + " traces no " + name_of(set) + " rays (no mirror or transparent material)";
    return v;
}

void trace_benchmark(benchmark::State& state, const std::string& name, Rays set, Kernel kernel) {
    const SceneData* s = nullptr;
    const Verdict* v = nullptr;
    try {
        s = &scene_data(name);
        v = &verdict(name, set, kernel);
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    if (!v->error.empty()) {
        state.SkipWithError(v->error.c_str());
        return;
    }
    const Replay& r = s->replay[int(set)];
    // Whole streams per thread, about an equal share of the rays each.
    const auto share_begin = [&](int t) {
        const std::size_t target = r.count * std::size_t(t) / std::size_t(state.threads());
        std::size_t k = 0, seen = 0;
        while (k < r.streams.size() && seen < target) seen += r.streams[k++].size();
        return k;
    };
    const std::size_t s0 = share_begin(state.thread_index());
    const std::size_t s1 = share_begin(state.thread_index() + 1);
    std::size_t share = 0;
    for (std::size_t k = s0; k < s1; ++k) share += r.streams[k].size();
    Results out(r.rays.padded_size());
    StreamResults scratch;
    const PinnedThread pin(state.threads() == 1);
    for (auto _ : state) {
        trace(*s, set, kernel, s0, s1, out, scratch);
        benchmark::ClobberMemory();
    }
    state.counters["rays_per_second"] =
        benchmark::Counter(double(share) * double(state.iterations()), benchmark::Counter::kIsRate);
    if (state.thread_index() == 0) {
        state.counters["rays"] = double(r.count);
        state.counters["streams"] = double(r.streams.size());
        state.counters["hits"] = v->hits;
        state.counters["hit_mismatches"] = v->hit_mismatches;
        state.counters["prim_mismatches"] = v->prim_mismatches;
        const bvh::TraversalStats& t = v->stats;
        if (!is_embree(kernel) && t.rays > 0) {
            state.counters["nodes_per_ray"] = double(t.node_visits) / double(t.rays);
            state.counters["prims_per_ray"] = double(t.prim_tests) / double(t.rays);
            if (t.packet_steps > 0) {
                state.counters["active_lanes_per_step"] =
                    double(t.active_lanes) / double(t.packet_steps);
                state.counters["active_lane_fraction"] =
                    double(t.active_lanes) / (double(t.packet_steps) * double(W));
            }
        }
    }
}

void build_pips(benchmark::State& state, const std::string& name) {
    const SceneData* s = nullptr;
    try {
        s = &scene_data(name);
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    bvh::BuildReport report;
    {
        const Geometry check = Geometry::build(s->input, bvh_config(), &report);
        // shape_count: spheres, cylinders and boxes (CSG trees are counted by their leaves).
        const std::size_t shapes =
            s->input.spheres.size() + s->input.cylinders.size() + s->input.boxes.size();
        if (check.triangle_count() != s->input.triangles.size() || check.shape_count() != shapes ||
            report.leaves == 0) {
            state.SkipWithError("Geometry::build lost primitives");
            return;
        }
    }
    Geometry geometry;
    for (auto _ : state) {
        geometry = Geometry::build(s->input, bvh_config());
        state.PauseTiming(); // the tree's destruction is not part of the build
        geometry = Geometry();
        state.ResumeTiming();
    }
    state.counters["triangles"] = double(s->input.triangles.size());
    state.counters["shapes"] = double(s->input.spheres.size() + s->input.cylinders.size() +
                                      s->input.boxes.size() + s->input.csg.size());
    state.counters["sah_cost"] = report.sah_cost;
    state.counters["nodes"] = double(report.nodes);
    state.counters["leaves"] = double(report.leaves);
    state.counters["duplicates"] = double(report.duplicates);
    state.counters["depth"] = report.depth;
}

#if defined(PIPS_HAVE_EMBREE)
void build_embree(benchmark::State& state, const std::string& name) {
    const SceneData* s = nullptr;
    try {
        s = &scene_data(name);
        const EmbreeScene check(s->input);
        const AABB a = check.bounds(), b = s->world.geometry.bounds();
        const float slack = 1e-4f * max_component(b.diagonal());
        for (int k = 0; k < 3; ++k)
            if (std::abs(a.lo[k] - b.lo[k]) > slack || std::abs(a.hi[k] - b.hi[k]) > slack) {
                state.SkipWithError("Embree's scene bounds differ from pips'");
                return;
            }
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    std::optional<EmbreeScene> embree;
    for (auto _ : state) {
        embree.emplace(s->input);
        state.PauseTiming();
        embree.reset();
        state.ResumeTiming();
    }
    state.counters["triangles"] = double(s->input.triangles.size());
}
#endif

// One pass of a kernel over every recorded stream, for --count: each in a function of its own,
// which callgrind names.
[[gnu::noinline]] void counted_pips1(const SceneData& s, Rays set, Results& out,
                                     StreamResults& scratch) {
    trace(s, set, Kernel::pips1, 0, s.replay[int(set)].streams.size(), out, scratch);
}
[[gnu::noinline]] void counted_pipsK(const SceneData& s, Rays set, Results& out,
                                     StreamResults& scratch) {
    trace(s, set, Kernel::pipsK, 0, s.replay[int(set)].streams.size(), out, scratch);
}
[[gnu::noinline]] void counted_embree1(const SceneData& s, Rays set, Results& out,
                                       StreamResults& scratch) {
    trace(s, set, Kernel::embree1, 0, s.replay[int(set)].streams.size(), out, scratch);
}
[[gnu::noinline]] void counted_embree16(const SceneData& s, Rays set, Results& out,
                                        StreamResults& scratch) {
    trace(s, set, Kernel::embree16, 0, s.replay[int(set)].streams.size(), out, scratch);
}

bool register_scene_benchmarks() {
    for (const std::string& name : scene::seed_scene_names()) {
        const std::string prefix = "scene/" + name + "/";
        benchmark::RegisterBenchmark((prefix + "build/pips").c_str(), build_pips, name)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
#if defined(PIPS_HAVE_EMBREE)
        benchmark::RegisterBenchmark((prefix + "build/embree").c_str(), build_embree, name)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
#endif
        for (Rays set : kRays)
            for (Kernel kernel : kKernels)
                benchmark::RegisterBenchmark(
                    (prefix + name_of(set) + "/" + name_of(kernel)).c_str(), trace_benchmark, name,
                    set, kernel)
                    ->Threads(1)
                    ->Threads(2)
                    ->UseRealTime()
                    ->Unit(benchmark::kMillisecond);
    }
    return true;
}

[[maybe_unused]] const bool registered = register_scene_benchmarks();

} // namespace

int count_scene_rays(const std::string& scene, const std::string& set_name) {
    const Rays* set = nullptr;
    for (const Rays& r : kRays)
        if (set_name == name_of(r) && r != Rays::secondary) set = &r;
    if (!set) {
        std::fprintf(stderr, "pips_bench: --count: rays must be camera or shadow, not '%s'\n",
                     set_name.c_str());
        return 1;
    }
    try {
        const SceneData& s = scene_data(scene);
        for (Kernel kernel : kKernels)
            if (const Verdict& v = verdict(scene, *set, kernel); !v.error.empty()) {
                std::fprintf(stderr, "pips_bench: --count %s %s: %s: %s\n", scene.c_str(),
                             set_name.c_str(), name_of(kernel), v.error.c_str());
                return 1;
            }
        const Replay& r = s.replay[int(*set)];
        Results out(r.rays.padded_size());
        StreamResults scratch;
        counted_pips1(s, *set, out, scratch);
        counted_pipsK(s, *set, out, scratch);
#if defined(PIPS_HAVE_EMBREE)
        counted_embree1(s, *set, out, scratch);
        counted_embree16(s, *set, out, scratch);
#endif
        std::printf("rays %zu\n", r.count);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pips_bench: --count %s %s: %s\n", scene.c_str(), set_name.c_str(),
                     e.what());
        return 1;
    }
    return 0;
}

} // namespace pips::bench
