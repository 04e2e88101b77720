// core/render/render.h: the adaptive renderer on a real scene: a golden image, thread
// independence, AOVs and the report.

#include <cmath>
#include <memory>
#include <random>

#include <tbb/task_arena.h>

#include "core/error.h"
#include "core/image/image_io.h"
#include "core/image/metrics.h"
#include "core/render/camera.h"
#include "core/render/render.h"
#include "core/render/wavefront.h"
#include "core/render/whitted.h"
#include "scene/builtin.h"
#include "tests/support/finite_image.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

RenderSettings small(int w, int h) {
    RenderSettings s;
    s.sampling.width = w, s.sampling.height = h;
    return s;
}

/// A square of [0, 1]^2 in z = 0 filling a 16 x 16 image exactly (seen head on, so each pixel
/// covers 4 x 4 texels of its 64 x 64 ambient map), lit by the ambient light alone: every pixel's
/// mean over its area is the value of its block of texels, block[y * 16 + x] for pixel (x, y).
World blocks_world(std::vector<float>& block, TextureSlot slot = TextureSlot::ambient) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    block.resize(16 * 16);
    for (float& b : block) b = u(rng);
    Image img(64, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int k = 0; k < 3; ++k) img.pixel(x, y)[k] = block[(y / 4) * 16 + x / 4];
    WorldInput w;
    w.name = "blocks";
    Material m;
    m.diffuse = {0, 0, 0};
    w.materials = {m};
    w.material_maps.resize(1);
    w.material_maps[0][slot] = {
        std::make_shared<const Texture>(img, TextureKind::colour), false, {}};
    if (slot == TextureSlot::diffuse) {
        m.ambient = {0, 0, 0};
        w.materials = {m};
        w.lights.push_back({{0.5f, 0.5f, 10.0f}, {1, 1, 1}}); // a point light by the camera
    }
    const Vec3 z{0, 0, 0};
    const auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
        w.geometry.triangles.push_back({a, b, c});
        w.triangle_material.push_back(0);
        w.surfaces.triangles.push_back(
            triangle_shading(a, b, c, z, z, z, a.x, a.y, b.x, b.y, c.x, c.y));
    };
    add({0, 0, 0}, {1, 0, 0}, {1, 1, 0});
    add({0, 0, 0}, {1, 1, 0}, {0, 1, 0});
    const float distance = 4.0f;
    w.camera = Camera::look_at({0.5f, 0.5f, distance}, {0.5f, 0.5f, 0.0f}, {0, 1, 0},
                               2.0f * std::atan(0.5f / distance));
    return build_world(std::move(w));
}

} // namespace

TEST_CASE("one sample reads a textured pixel's mean wherever in the pixel it falls",
          "[render][textured]") {
    // Texture lookups filter a sample's region around the region's centre, not around the
    // sample: with one jittered sample per pixel each pixel is its block's value, for any seed.
    // Filtered around the samples, a lookup would mix in the neighbouring blocks (off by up to
    // 0.27 here). What is left is the cone's width, which is the central pixel's angle times
    // the distance: towards the corners it overstates the footprint by up to 3%, and the
    // lookups blend in a little of the next mip level.
    std::vector<float> block;
    const World world = blocks_world(block);
    RenderSettings s = small(16, 16);
    s.sampling.spp_min = s.sampling.spp_max = 1;
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
        s.sampling.seed = seed;
        const Image image = render(world, s);
        double worst = 0.0;
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x)
                worst = std::max(worst, double(std::fabs(image.pixel(x, y)[0] -
                                                         block[std::size_t(y * 16 + x)])));
        INFO("seed " << seed);
        CHECK(worst < 0.03);
    }
}

TEST_CASE("the error rule's colour tones a diffuse map's pattern down by half",
          "[render][textured]") {
    // A purely diffuse square whose diffuse map is a grid of random grey blocks, lit from the
    // camera: a sample's colour is its block's grey times the light there, and the error rule's
    // colour (Shaded::plain) goes halfway from it to the map's mean times the same light.
    std::vector<float> block;
    const World world = blocks_world(block, TextureSlot::diffuse);
    RenderSettings s = small(16, 16);
    std::vector<float> x, y;
    for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) x.push_back(float(i) + 0.5f), y.push_back(float(j) + 0.5f);
    std::vector<Shaded> out(x.size());
    WaveCounters counters;
    shade_batch(world, s, x.data(), y.data(), x.size(), 1.0f, out.data(), counters);
    double mean = 0.0;
    for (const float b : block) mean += b;
    mean /= double(block.size());
    // The map's mean is the last mip level's texel: 64 x 64 texels halve evenly, so it is the
    // mean of the blocks up to float rounding.
    double worst = 0.0, lo = 1e9, hi = -1e9;
    int checked = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
        // Under 1/16 of the mean the factor to the mean is clamped to 8.
        const double grey = block[i], c = out[i].colour.x;
        if (grey < 0.1) continue;
        ++checked;
        const double light = c / grey; // what the block reflects per unit of diffuse colour
        worst = std::max(worst, std::fabs(out[i].plain.x - 0.5 * (c + mean * light)));
        lo = std::min(lo, c), hi = std::max(hi, c);
    }
    INFO("colours " << lo << " .. " << hi);
    CHECK(checked > 200);
    CHECK(hi - lo > 0.3); // the pattern is there to tone down
    CHECK(worst < 2e-3);
    // Without a map the error rule sees the colour itself.
    const World plain_world = blocks_world(block, TextureSlot::ambient);
    shade_batch(plain_world, s, x.data(), y.data(), x.size(), 1.0f, out.data(), counters);
    for (const Shaded& o : out)
        CHECK((o.plain.x == o.colour.x && o.plain.y == o.colour.y && o.plain.z == o.colour.z));
}

TEST_CASE("the test scene matches its golden image", "[render]") {
    // tests/data/golden_test_32x24.exr is `pips render test -W 32 -H 24 --refine mitchell -o
    // ...` (1-64 spp, seed 0: the defaults of the commit that added it, when the seed's rule was
    // the default); re-make it so when shading changes on purpose. Tolerance: the EXR's
    // half-float rounding, under 1e-3 RMSE.
    const World world = scene::builtin_scene("test");
    RenderSettings seed_rule = small(32, 24);
    seed_rule.sampling.refine = RefineRule::mitchell;
    const Image image = render(world, seed_rule);
    test::require_finite(image);
    const Image golden = read_image(std::string(PIPS_TEST_DATA) + "/golden_test_32x24.exr");
    REQUIRE(golden.width == 32);
    const double error = rmse(image, golden);
    INFO("rmse " << error);
    CHECK(error < 1e-3);
    // And the tolerance is tight enough to see a different image: another seed moves samples.
    RenderSettings other = seed_rule;
    other.sampling.seed = 3;
    CHECK(rmse(render(world, other), golden) > 2 * error);
}

TEST_CASE("the renderer gives one image for any thread count", "[render]") {
    const World world = scene::builtin_scene("test");
    RenderSettings s = small(64, 48);
    s.aovs = {"spp", "depth", "normal"};
    Image one, two;
    RenderReport r1, r2;
    tbb::task_arena(1).execute([&] { one = render(world, s, &r1); });
    tbb::task_arena(2).execute([&] { two = render(world, s, &r2); });
    test::require_finite(one);
    test::require_finite(two);
    CHECK(one.rgb == two.rgb);
    REQUIRE(one.channels.size() == 5);
    for (std::size_t c = 0; c < one.channels.size(); ++c)
        CHECK(one.channels[c].values == two.channels[c].values);
    CHECK(r1.samples == r2.samples);
    CHECK(r1.shadow_rays == r2.shadow_rays);
    // The report adds up: one camera ray per sample, spp between the limits.
    CHECK(r1.camera_rays == r1.samples);
    CHECK(r1.max_spp <= 64);
    CHECK(r1.mean_spp >= 1.0);
    CHECK(r1.mean_spp < 64.0);
    double spp_sum = 0;
    for (float v : one.channels[0].values) spp_sum += v;
    CHECK(spp_sum == double(r1.samples));
}

TEST_CASE("renderer settings are checked before any work", "[render][errors]") {
    const World world = scene::builtin_scene("test");
    RenderSettings s = small(8, 8);
    s.aovs = {"sparkle"};
    CHECK_THROWS_WITH(render(world, s), Catch::Contains("unknown AOV"));
    s = small(8, 8);
    s.sampling.spp_max = 3;
    CHECK_THROWS_AS(render(world, s), Error);
}

TEST_CASE("wave shading agrees with shading one ray at a time", "[render][wavefront]") {
    // The per-ray recursion (whitted_shade_hit) is the oracle: same terms, another order of sums.
    const World world = scene::builtin_scene("test");
    RayStream camera;
    const int w = 96, h = 72;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            camera.push(camera_rays<1>(world.camera, w, h, float(x) + 0.37f, float(y) + 0.61f));
    std::vector<Vec3> waves(camera.size());
    WaveCounters wc;
    // Cut-off 0: the recursion spawns a mirror ray wherever the specular colour is non-zero.
    shade_waves(world, camera, {4, 0.0f}, waves.data(), wc);
    WhittedCounters rc;
    double worst = 0;
    for (std::size_t i = 0; i < camera.size(); ++i) {
        const Ray r = camera.ray(i);
        const Vec3 one = whitted_shade_hit(world, r, world.geometry.intersect1(r), 0, 4, rc);
        for (int k = 0; k < 3; ++k)
            worst = std::max(worst, double(std::fabs(one[k] - waves[i][k])) /
                                        std::max(1.0, double(std::fabs(one[k]))));
    }
    CHECK(worst < 1e-5);
    CHECK(wc.shadow == rc.shadow);
    CHECK(wc.reflection == rc.reflection);
    CHECK(wc.reflection > 0); // the mirror sphere is in view
}

TEST_CASE("albedo and cost AOVs describe each pixel's centre ray", "[render][aov]") {
    const World world = scene::builtin_scene("test");
    RenderSettings s = small(40, 30);
    s.sampling.spp_max = 1;
    s.aovs = {"albedo", "cost"};
    const Image image = render(world, s);
    test::require_finite(image);
    REQUIRE(image.channels.size() == 4);
    CHECK(image.channels[0].name == "albedo.R");
    CHECK(image.channels[3].name == "cost");
    double hit_cost = 0, miss_cost = 0;
    int hits = 0, misses = 0;
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) {
            const std::size_t i = std::size_t(y) * 40 + std::size_t(x);
            const Ray r = camera_rays<1>(world.camera, 40, 30, float(x) + 0.5f, float(y) + 0.5f);
            const Hit hit = world.geometry.intersect1(r);
            const float cost = image.channels[3].values[i];
            if (hit.prim >= 0) {
                const Vec3 d = world.materials[std::size_t(world.material_of(hit))].diffuse;
                CHECK(image.channels[0].values[i] == d.x);
                CHECK(image.channels[2].values[i] == d.z);
                hit_cost += cost, ++hits;
            } else {
                CHECK(image.channels[1].values[i] == 0.0f);
                miss_cost += cost, ++misses;
            }
            CHECK(cost >= 1.0f); // the root at least
        }
    REQUIRE(hits > 0);
    REQUIRE(misses > 0);
    CHECK(hit_cost / hits > miss_cost / misses); // hits do more work than rays into the sky
}
