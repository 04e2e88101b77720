// pips_bench: Google Benchmark's main, with two options of its own, taken out before Google
// Benchmark reads the rest:
//   --mesh FILE.obj      the trace suite on that mesh too (mesh/<stem>/...); repeatable. Without
//                        a --benchmark_filter only the mesh benchmarks run.
//   --write-obj PILE F   writes card pile PILE (cards7, cards7_fine) as OBJ file F, cards only
//                        (not the table), and exits: a mesh to try --mesh on.
//   --spatial-splits=on|off  pips' BVHs with or without spatial splits (bvh::Config); the
//                        default is bvh::Config's (bench/bvh_config.h).
//   --count SCENE RAYS   traces a seed scene's recorded camera or shadow rays once through each
//                        kernel and exits: instruction counts under callgrind
//                        (bench/scene_bench.h, scripts/kernel_counts).

#include <charconv>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bvh_config.h"
#include "bench/card_pile.h"
#include "bench/mesh_scene.h"
#include "bench/scene_bench.h"
#include "bench/trace_bench.h"

int main(int argc, char** argv) {
    std::vector<char*> rest = {argv[0]};
    std::vector<std::string> meshes;
    std::string pile, obj, count_scene, count_rays;
    bool filtered = false;
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string_view a = argv[i];
            if (a == "--mesh" || a == "--write-obj") {
                const int values = a == "--mesh" ? 1 : 2;
                if (i + values >= argc) {
                    std::fprintf(stderr, "pips_bench: %s needs %s\n", argv[i],
                                 values == 1 ? "a file" : "a card pile and a file");
                    return 2;
                }
                if (a == "--mesh") {
                    meshes.push_back(argv[++i]);
                } else {
                    pile = argv[++i];
                    obj = argv[++i];
                }
                continue;
            }
            if (a == "--count") {
                if (i + 2 >= argc) {
                    std::fprintf(stderr, "pips_bench: --count needs a scene and camera|shadow\n");
                    return 2;
                }
                count_scene = argv[i + 1];
                count_rays = argv[i + 2];
                i += 2;
                continue;
            }
            if (a == "--spatial-splits=on" || a == "--spatial-splits=off") {
                pips::bench::bvh_config().spatial_splits = a.ends_with("on");
                continue;
            }
            // The SAH settings of every pips tree (bvh::Config): a cost above 0, 1 to 255 per leaf.
            const bool cost = a.rfind("--traversal-cost=", 0) == 0;
            if (cost || a.rfind("--max-leaf-size=", 0) == 0) {
                const std::string_view v = a.substr(a.find('=') + 1);
                float x = 0;
                const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
                const bool ok =
                    ec == std::errc() && end == v.data() + v.size() &&
                    (cost ? x > 0.0f && x < 1e6f : x >= 1.0f && x <= 255.0f && x == float(int(x)));
                if (!ok) {
                    std::fprintf(stderr, "pips_bench: %s: expected %s\n", argv[i],
                                 cost ? "a cost above 0" : "an integer from 1 to 255");
                    return 2;
                }
                if (cost)
                    pips::bench::bvh_config().traversal_cost = x;
                else
                    pips::bench::bvh_config().max_leaf_size = int(x);
                continue;
            }
            if (a.rfind("--spatial-splits", 0) == 0) {
                std::fprintf(stderr, "pips_bench: %s: use --spatial-splits=on or =off\n", argv[i]);
                return 2;
            }
            if (a.rfind("--mesh=", 0) == 0) {
                meshes.push_back(std::string(a.substr(7)));
                continue;
            }
            filtered |= a.rfind("--benchmark_filter", 0) == 0;
            rest.push_back(argv[i]);
        }
        if (!count_scene.empty()) return pips::bench::count_scene_rays(count_scene, count_rays);
        if (!obj.empty()) {
            const pips::bench::CardPile& p = pips::bench::cached_card_pile(pile);
            // The table's two triangles come last: a mesh framed on its own is the cards alone.
            std::vector<pips::TriangleInput> cards(p.input.triangles.begin(),
                                                   p.input.triangles.end() - 2);
            pips::bench::write_obj(cards, obj);
            std::printf("pips_bench: wrote %zu triangles of %s to %s\n", cards.size(), pile.c_str(),
                        obj.c_str());
            return 0;
        }
        for (const std::string& m : meshes) pips::bench::register_mesh_benchmarks(m);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pips_bench: %s\n", e.what());
        return 1;
    }
    static char mesh_filter[] = "--benchmark_filter=^mesh/";
    if (!meshes.empty() && !filtered) rest.push_back(mesh_filter);
    int count = int(rest.size());
    rest.push_back(nullptr);
    benchmark::Initialize(&count, rest.data());
    if (benchmark::ReportUnrecognizedArguments(count, rest.data())) return 2;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
