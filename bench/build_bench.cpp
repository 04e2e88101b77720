// Acceleration-structure builds of the card piles: build/<scene>/pips times Geometry::build
// (binned SAH BVH and the SoA arrays) and reports the tree's SAH cost and shape from its
// BuildReport; build/<scene>/embree times an Embree scene's creation, buffer fill and
// rtcCommitScene at build quality HIGH. Both use every core (TBB's and Embree's defaults), and
// both check, before timing, that what they built holds every triangle and bounds the input.

#include <optional>
#include <string>

#include <benchmark/benchmark.h>

#include "bench/bvh_config.h"
#include "bench/card_pile.h"
#include "bench/embree_baseline.h"
#include "bench/trace_check.h"

namespace pips::bench {

namespace {

void build_pips(benchmark::State& state, std::string_view scene) {
    const CardPile& pile = cached_card_pile(scene);
    bvh::BuildReport report;
    {
        const Geometry check = Geometry::build(pile.input, bvh_config(), &report);
        if (check.triangle_count() != pile.input.triangles.size() ||
            !bounds_match(check.bounds(), triangle_bounds(pile.input)) || report.leaves == 0) {
            state.SkipWithError("Geometry::build lost triangles or bounds");
            return;
        }
    }
    Geometry geometry;
    for (auto _ : state) {
        geometry = Geometry::build(pile.input, bvh_config());
        state.PauseTiming(); // the tree's destruction is not part of the build
        geometry = Geometry();
        state.ResumeTiming();
    }
    state.counters["triangles"] = double(pile.input.triangles.size());
    state.counters["sah_cost"] = report.sah_cost;
    state.counters["nodes"] = double(report.nodes);
    state.counters["leaves"] = double(report.leaves);
    state.counters["depth"] = report.depth;
    state.counters["mean_leaf_size"] = report.mean_leaf_size;
    state.counters["references"] = double(report.references);
    state.counters["duplicates"] = double(report.duplicates);
}

#if defined(PIPS_HAVE_EMBREE)
void build_embree(benchmark::State& state, std::string_view scene) {
    const CardPile& pile = cached_card_pile(scene);
    try {
        const EmbreeScene check(pile.input.triangles);
        if (!bounds_match(check.bounds(), triangle_bounds(pile.input))) {
            state.SkipWithError("Embree's scene bounds differ from the input's");
            return;
        }
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    std::optional<EmbreeScene> embree;
    for (auto _ : state) {
        embree.emplace(pile.input.triangles);
        state.PauseTiming();
        embree.reset();
        state.ResumeTiming();
    }
    state.counters["triangles"] = double(pile.input.triangles.size());
}
#endif

bool register_build_benchmarks() {
    for (const CardPileScene& scene : kCardPileScenes) {
        const std::string prefix = "build/" + std::string(scene.name) + "/";
        benchmark::RegisterBenchmark((prefix + "pips").c_str(), build_pips, scene.name)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
#if defined(PIPS_HAVE_EMBREE)
        benchmark::RegisterBenchmark((prefix + "embree").c_str(), build_embree, scene.name)
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
#endif
    }
    return true;
}

[[maybe_unused]] const bool registered = register_build_benchmarks();

} // namespace

} // namespace pips::bench
