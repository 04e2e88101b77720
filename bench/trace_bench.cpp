// Ray throughput on the card piles: trace/<scene>/<rays>/<kernel>, and on meshes given with
// pips_bench --mesh FILE.obj: mesh/<stem>/<rays>/<kernel> (bench/mesh_scene.h). Closest hit for
// primary and incoherent rays and any hit for shadow rays, by pips' single-ray (pips1) and packet
// (pipsK, K = W) kernels and by Embree's rtcIntersect1/16 and rtcOccluded1/16 (embree1, embree16)
// on the same triangles and rays, with 1 and 2 threads each taking an equal share of the packets.
//
// Before a kernel is timed its results over the whole ray set are compared with pips' scalar
// reference (Geometry::intersect1 / occluded1): pips kernels must find exactly the reference's
// hit count and the same primitive (or occlusion answer) for at least 99.99% of the rays;
// Embree, whose triangle test is not watertight, must come within 0.01% of the hit count. Both
// must match the sum of hit distances over rays that both hit to a relative 1e-4.

#include "bench/trace_bench.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bvh_config.h"
#include "bench/card_pile.h"
#include "bench/embree_baseline.h"
#include "bench/mesh_scene.h"
#include "bench/pinned_thread.h"
#include "bench/ray_sets.h"
#include "bench/trace_check.h"
#include "core/error.h"

namespace pips::bench {

namespace {

enum class RaySet { primary, shadow, incoherent };
constexpr RaySet kRaySets[] = {RaySet::primary, RaySet::shadow, RaySet::incoherent};

const char* name_of(RaySet set) {
    switch (set) {
    case RaySet::primary:
        return "primary";
    case RaySet::shadow:
        return "shadow";
    case RaySet::incoherent:
        return "incoherent";
    }
    return "";
}
/// Shadow rays ask whether anything is in the way; the others want the closest hit.
bool any_hit(RaySet set) {
    return set == RaySet::shadow;
}

/// A scene with everything its trace benchmarks share: the pips and Embree acceleration
/// structures, the ray sets and the reference results.
struct TraceScene {
    Geometry geometry;
    bvh::BuildReport build; ///< its tree's SAH cost and duplicates, reported with the rates
#if defined(PIPS_HAVE_EMBREE)
    std::unique_ptr<EmbreeScene> embree;
#endif
    RayStream rays[3];
    std::unique_ptr<Results> reference[3];

    const RayStream& rays_of(RaySet set) const {
        return rays[int(set)];
    }
    const Results& reference_of(RaySet set) const {
        return *reference[int(set)];
    }
};

/// The triangles a trace scene is made of, with the camera of its primary rays, the light of its
/// shadow rays and the box its incoherent rays start in.
struct TraceSource {
    const GeometryInput* input = nullptr;
    Camera camera;
    Vec3 light;
    AABB ray_bounds;
};

/// The meshes given with --mesh, by their key "mesh:<stem>" (card piles are keyed by name).
std::map<std::string, MeshScene, std::less<>>& meshes() {
    static std::map<std::string, MeshScene, std::less<>> loaded;
    return loaded;
}
constexpr std::string_view kMeshKey = "mesh:";

TraceSource source_of(std::string_view key) {
    if (key.substr(0, kMeshKey.size()) == kMeshKey) {
        const MeshScene& m = meshes().at(std::string(key));
        return {&m.input, m.camera, m.light, m.bounds};
    }
    const CardPile& pile = cached_card_pile(key);
    return {&pile.input, pile.camera, pile.light, pile.card_bounds};
}

std::unique_ptr<TraceScene> make_trace_scene(std::string_view key) {
    auto s = std::make_unique<TraceScene>();
    const TraceSource source = source_of(key);
    const GeometryInput& input = *source.input;
    s->geometry = Geometry::build(input, bvh_config(), &s->build);
#if defined(PIPS_HAVE_EMBREE)
    s->embree = std::make_unique<EmbreeScene>(input.triangles);
#endif
    s->rays[int(RaySet::primary)] = primary_rays(source.camera, kPrimaryWidth, kPrimaryHeight);
    s->rays[int(RaySet::incoherent)] =
        incoherent_rays(source.ray_bounds, kIncoherentCount, kIncoherentSeed);
    for (RaySet set : {RaySet::primary, RaySet::incoherent})
        s->reference[int(set)] = reference_results(s->geometry, s->rays_of(set), false);
    s->rays[int(RaySet::shadow)] = shadow_rays(
        s->rays_of(RaySet::primary), s->reference_of(RaySet::primary).hits, input, source.light);
    s->reference[int(RaySet::shadow)] =
        reference_results(s->geometry, s->rays_of(RaySet::shadow), true);
    return s;
}

/// The scene of that key, built on first use (the first caller builds while others wait).
const TraceScene& trace_scene(std::string_view name) {
    static std::mutex mutex;
    static std::map<std::string, std::unique_ptr<TraceScene>, std::less<>> scenes;
    const std::lock_guard lock(mutex);
    auto it = scenes.find(name);
    if (it == scenes.end()) it = scenes.emplace(std::string(name), make_trace_scene(name)).first;
    return *it->second;
}

#if defined(PIPS_HAVE_EMBREE)
Coherence coherence_of(RaySet set) {
    return set == RaySet::incoherent ? Coherence::incoherent : Coherence::coherent;
}
#endif

/// Runs kernel over rays first .. last - 1 (multiples of 16) of the set into out.
/// pips' kernels count into stats when it is not null (a counting pass, not the timed one).
void trace(const TraceScene& s, RaySet set, Kernel kernel, std::size_t first, std::size_t last,
           Results& out, bvh::TraversalStats* stats = nullptr) {
    const RayStream& rays = s.rays_of(set);
    const bool any = any_hit(set);
    switch (kernel) {
    case Kernel::pips1:
        for (std::size_t i = first; i < std::min(last, rays.size()); ++i) {
            if (any)
                out.occluded[i] = s.geometry.occluded1(rays.ray(i), stats);
            else
                out.hits.store(i, s.geometry.intersect1(rays.ray(i), stats));
        }
        return;
    case Kernel::pipsK:
        for (std::size_t p = first; p < last; p += W) {
            const vbool<W> active = rays.active<W>(p);
            if (none(active)) continue; // a packet of padding only
            if (any) {
                const std::uint32_t bits =
                    movemask(s.geometry.occluded<W>(rays.packet<W>(p), active, stats));
                for (int l = 0; l < W; ++l) out.occluded[p + l] = (bits >> l) & 1u;
            } else {
                out.hits.store<W>(p, s.geometry.intersect<W>(rays.packet<W>(p), active, stats));
            }
        }
        return;
    case Kernel::embree1:
    case Kernel::embree16:
#if defined(PIPS_HAVE_EMBREE)
        if (kernel == Kernel::embree1) {
            if (any)
                s.embree->occluded1(rays, first, last, out.occluded, coherence_of(set));
            else
                s.embree->intersect1(rays, first, last, out.hits, coherence_of(set));
        } else {
            if (any)
                s.embree->occluded16(rays, first, last, out.occluded, coherence_of(set));
            else
                s.embree->intersect16(rays, first, last, out.hits, coherence_of(set));
        }
#endif
        return;
    }
}

/// The kernel's verdict on the set, computed on first use by a single-threaded pass over every
/// ray and kept for the other thread counts and repetitions.
const Verdict& verdict(std::string_view scene, RaySet set, Kernel kernel) {
    static std::mutex mutex;
    static std::map<std::string, Verdict> verdicts;
    const std::string key = std::string(scene) + "/" + name_of(set) + "/" + name_of(kernel);
    const TraceScene& s = trace_scene(scene);
    const std::lock_guard lock(mutex);
    if (auto it = verdicts.find(key); it != verdicts.end()) return it->second;
    const RayStream& rays = s.rays_of(set);
    Results got(rays.padded_size());
    bvh::TraversalStats stats;
    trace(s, set, kernel, 0, rays.padded_size(), got, &stats);
    Verdict& v = verdicts[key] =
        compare(got, s.reference_of(set), rays.size(), any_hit(set), !is_embree(kernel));
    v.stats = stats;
    return v;
}

void trace_benchmark(benchmark::State& state, std::string_view scene, RaySet set, Kernel kernel) {
    const TraceScene* s = nullptr;
    const Verdict* v = nullptr;
    try {
        s = &trace_scene(scene);
        v = &verdict(scene, set, kernel);
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    if (!v->error.empty()) {
        state.SkipWithError(v->error.c_str());
        return;
    }
    const RayStream& rays = s->rays_of(set);
    // Equal shares of whole 16-ray packets, so no two threads write one cache line of results.
    const std::size_t packets = rays.padded_size() / 16;
    const auto share_begin = [&](int t) {
        return 16 * (packets * std::size_t(t) / std::size_t(state.threads()));
    };
    const std::size_t first = share_begin(state.thread_index());
    const std::size_t last = share_begin(state.thread_index() + 1);
    Results out(rays.padded_size());
    const PinnedThread pin(state.threads() == 1);
    for (auto _ : state) {
        trace(*s, set, kernel, first, last, out);
        benchmark::ClobberMemory();
    }
    const std::size_t share = std::min(last, rays.size()) - std::min(first, rays.size());
    // Summed over threads and divided by the wall time (UseRealTime): the rays per second of
    // the whole process.
    state.counters["rays_per_second"] =
        benchmark::Counter(double(share) * double(state.iterations()), benchmark::Counter::kIsRate);
    if (state.thread_index() == 0) {
        state.counters["rays"] = double(rays.size());
        state.counters["hits"] = v->hits;
        state.counters["hit_mismatches"] = v->hit_mismatches;
        state.counters["prim_mismatches"] = v->prim_mismatches;
        // Traversal counters of the counting pass, per ray; packet steps are node and leaf
        // visits of a whole packet, and active_lane_fraction the mean share of its lanes live.
        const bvh::TraversalStats& t = v->stats;
        if (!is_embree(kernel) && t.rays > 0) {
            state.counters["sah_cost"] = s->build.sah_cost;
            state.counters["duplicates"] = double(s->build.duplicates);
            state.counters["nodes_per_ray"] = double(t.node_visits) / double(t.rays);
            state.counters["prims_per_ray"] = double(t.prim_tests) / double(t.rays);
            if (t.packet_steps > 0)
                state.counters["active_lane_fraction"] =
                    double(t.active_lanes) / (double(t.packet_steps) * double(W));
        }
    }
}

std::string cpu_model() {
    std::ifstream cpuinfo("/proc/cpuinfo");
    for (std::string line; std::getline(cpuinfo, line);)
        if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos)
            return line.substr(line.find(':') + 2);
    return "unknown";
}

void register_scene(const std::string& prefix, std::string_view scene, std::string_view key) {
    for (RaySet set : kRaySets)
        for (Kernel kernel : kKernels) {
            const std::string name =
                prefix + "/" + std::string(scene) + "/" + name_of(set) + "/" + name_of(kernel);
            benchmark::RegisterBenchmark(name.c_str(), trace_benchmark, key, set, kernel)
                ->Threads(1)
                ->Threads(2)
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
        }
}

bool register_trace_benchmarks() {
    benchmark::AddCustomContext("cpu_model", cpu_model());
#if defined(__clang__)
    benchmark::AddCustomContext("compiler", "clang " __clang_version__);
#else
    benchmark::AddCustomContext("compiler", "g++ " __VERSION__);
#endif
    benchmark::AddCustomContext("pips_isa", has_width<16> ? "AVX-512" : "AVX2");
    benchmark::AddCustomContext("pips_packet_width", std::to_string(W));
#if defined(PIPS_HAVE_EMBREE)
    benchmark::AddCustomContext("embree", embree_summary());
#endif
    for (const CardPileScene& scene : kCardPileScenes)
        register_scene("trace", scene.name, scene.name);
    return true;
}

[[maybe_unused]] const bool registered = register_trace_benchmarks();

} // namespace

void register_mesh_benchmarks(const std::string& path) {
    MeshScene mesh = load_mesh_scene(path);
    const std::string key = std::string(kMeshKey) + mesh.name;
    if (meshes().count(key))
        throw Error("two meshes named '" + mesh.name +
                    "': the benchmarks' names need their "
                    "files' stems to differ");
    const std::string name = mesh.name;
    const auto& stored = *meshes().emplace(key, std::move(mesh)).first;
    // The benchmark keeps a view of the key: the map's, which lives as long as the process.
    register_scene("mesh", name, stored.first);
}

} // namespace pips::bench
