// The measurements behind the node layouts (docs/bvh.md): the same rays, one at a time and in
// packets, through the binary tree and through its 8-wide collapse. Checked before timing: both
// layouts give identical hits.

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <benchmark/benchmark.h>

#include "bench/card_pile.h"
#include "bench/ray_sets.h"

namespace pips::bench {
namespace {

struct LayoutScene {
    Geometry binary, wide;
    RayStream primary, incoherent;
};

const LayoutScene& layout_scene(const std::string& name) {
    static std::map<std::string, std::unique_ptr<LayoutScene>> cache;
    static std::mutex mutex;
    std::lock_guard lock(mutex);
    auto& slot = cache[name];
    if (!slot) {
        const CardPile& pile = cached_card_pile(name);
        slot = std::make_unique<LayoutScene>();
        bvh::Config binary;
        binary.wide_single_rays = false;
        binary.wide_packets = false;
        slot->binary = Geometry::build(pile.input, binary);
        slot->wide = Geometry::build(pile.input);
        slot->primary = primary_rays(pile.camera, kPrimaryWidth, kPrimaryHeight);
        slot->incoherent = incoherent_rays(pile.card_bounds, kIncoherentCount, kIncoherentSeed);
    }
    return *slot;
}

void BM_layout(benchmark::State& state, const std::string& scene, bool incoherent, bool wide) {
    const LayoutScene& s = layout_scene(scene);
    const RayStream& rays = incoherent ? s.incoherent : s.primary;
    const Geometry& g = wide ? s.wide : s.binary;
    for (std::size_t i = 0; i < rays.size(); i += 97) {
        const Hit a = s.binary.intersect1(rays.ray(i)), b = s.wide.intersect1(rays.ray(i));
        if (a.prim != b.prim || a.t != b.t) {
            state.SkipWithError("binary and wide layouts disagree");
            return;
        }
    }
    std::size_t next = 0, traced = 0;
    for (auto _ : state) {
        // A slice per iteration, so one iteration stays short on the 1M-triangle scene.
        for (int k = 0; k < 4096; ++k, next = (next + 1) % rays.size()) {
            const Hit h = g.intersect1(rays.ray(next));
            benchmark::DoNotOptimize(h.t);
        }
        traced += 4096;
    }
    state.counters["rays_per_second"] =
        benchmark::Counter(double(traced), benchmark::Counter::kIsRate);
}

/// The packet layout: coherent camera packets of W rays through the binary tree (every lane
/// tested at every node) and through the 8-wide tree (frustum culling).
void BM_packet_layout(benchmark::State& state, const std::string& scene, bool wide) {
    const LayoutScene& s = layout_scene(scene);
    const RayStream& rays = s.primary;
    const Geometry& g = wide ? s.wide : s.binary;
    for (std::size_t i = 0; i < rays.size(); i += 97 * W) {
        const vbool<W> active = rays.active<W>(i);
        const HitK<W> a = s.binary.intersect<W>(rays.packet<W>(i), active);
        const HitK<W> b = s.wide.intersect<W>(rays.packet<W>(i), active);
        const vbool<W> same = float_mask(a.prim == b.prim) & (a.t == b.t);
        if ((movemask(same) & movemask(active)) != movemask(active)) {
            state.SkipWithError("binary and wide packet kernels disagree");
            return;
        }
    }
    std::size_t next = 0, traced = 0;
    for (auto _ : state) {
        for (int k = 0; k < 4096; k += W, next = (next + W) % rays.padded_size()) {
            const HitK<W> h = g.intersect<W>(rays.packet<W>(next), rays.active<W>(next));
            benchmark::DoNotOptimize(h.t);
        }
        traced += 4096;
    }
    state.counters["rays_per_second"] =
        benchmark::Counter(double(traced), benchmark::Counter::kIsRate);
}

const bool registered = [] {
    for (const CardPileScene& scene : kCardPileScenes)
        for (bool wide : {false, true}) {
            const std::string name = "layout/" + std::string(scene.name) + "/primary/" +
                                     (wide ? "bvh8_packets" : "bvh2_packets");
            benchmark::RegisterBenchmark(name.c_str(), BM_packet_layout, std::string(scene.name),
                                         wide)
                ->UseRealTime();
        }
    for (const CardPileScene& scene : kCardPileScenes) {
        for (bool incoherent : {false, true}) {
            for (bool wide : {false, true}) {
                const std::string name = "layout/" + std::string(scene.name) + "/" +
                                         (incoherent ? "incoherent" : "primary") + "/" +
                                         (wide ? "bvh8" : "bvh2");
                benchmark::RegisterBenchmark(name.c_str(), BM_layout, std::string(scene.name),
                                             incoherent, wide)
                    ->UseRealTime();
            }
        }
    }
    return true;
}();

} // namespace
} // namespace pips::bench
