// pips_spatial_trace: one pass of camera rays (closest hit) and their shadow rays (any hit)
// through a scene's tree, built with or without spatial splits, for instruction counts under
// valgrind --tool=callgrind (docs/bvh.md, "Spatial splits"). The traced part is trace_pass, so
//   valgrind --tool=callgrind --toggle-collect='*trace_pass*' pips_spatial_trace SCENE on|off
// counts only it. SCENE: cards7 (the card pile, 512x384 rays) or mixed (40,000 small triangles
// and 2,000 long slivers in a cube, seeded; the case spatial splits are for).

#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "bench/card_pile.h"
#include "bench/ray_sets.h"
#include "core/geometry/geometry.h"

namespace {

using namespace pips;

GeometryInput mixed_scene() {
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), small(-0.03f, 0.03f), w(-0.02f, 0.02f);
    GeometryInput in;
    for (int i = 0; i < 40000; ++i) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        TriangleInput t;
        for (Vec3* v : {&t.v0, &t.v1, &t.v2}) *v = c + Vec3{small(rng), small(rng), small(rng)};
        in.triangles.push_back(t);
    }
    for (int i = 0; i < 2000; ++i) {
        const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
        in.triangles.push_back({a, b, b + Vec3{w(rng), w(rng), w(rng)}});
    }
    return in;
}

[[gnu::noinline]] std::size_t trace_pass(const Geometry& g, const RayStream& camera,
                                         const RayStream& shadow, HitStream& hits,
                                         std::vector<std::uint8_t>& occluded) {
    g.intersect(camera, hits);
    g.occluded(shadow, occluded);
    std::size_t n = 0;
    for (std::size_t i = 0; i < camera.size(); ++i) n += hits.prim[i] >= 0;
    for (std::size_t i = 0; i < shadow.size(); ++i) n += occluded[i];
    return n;
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 3 || (std::strcmp(argv[2], "on") != 0 && std::strcmp(argv[2], "off") != 0)) {
        std::fprintf(stderr, "usage: pips_spatial_trace cards7|mixed on|off\n");
        return 2;
    }
    const std::string scene = argv[1];
    GeometryInput input;
    Camera camera;
    Vec3 light;
    if (scene == "cards7") {
        const bench::CardPile& pile = bench::cached_card_pile("cards7");
        input = pile.input, camera = pile.camera, light = pile.light;
    } else if (scene == "mixed") {
        input = mixed_scene();
        camera = Camera::look_at({0.3f, -0.4f, 3.5f}, {0, 0, 0}, {0, 1, 0}, 0.785398f);
        light = {2, 3, 4};
    } else {
        std::fprintf(stderr, "pips_spatial_trace: no scene %s\n", argv[1]);
        return 2;
    }
    bvh::Config config;
    config.spatial_splits = std::strcmp(argv[2], "on") == 0;
    bvh::BuildReport report;
    const Geometry g = Geometry::build(input, config, &report);
    const RayStream primary = bench::primary_rays(camera, 512, 384);
    HitStream hits;
    g.intersect(primary, hits);
    const RayStream shadow = bench::shadow_rays(primary, hits, input, light);
    std::vector<std::uint8_t> occluded;
    const std::size_t answers = trace_pass(g, primary, shadow, hits, occluded);
    std::printf("%s spatial %s: %zu triangles, %zu duplicates, SAH %.2f; %zu camera and %zu "
                "shadow rays, %zu hits and occlusions\n",
                scene.c_str(), argv[2], g.triangle_count(), report.duplicates, report.sah_cost,
                primary.size(), shadow.size(), answers);
    return 0;
}
