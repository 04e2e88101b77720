// Shading: wave shading throughput with texture maps off and on (a diffuse map and a bump map on a
// card-sized mesh), and area-light soft shadows, the corners and the seed's rules against fixed ray
// counts, each with its error against a 1024-ray reference on a penumbra scene.
//
// Each benchmark checks its result before timing: the textured frame agrees with the one-ray
// oracle and differs from the untextured one; the shadow images are not blank.

#include <cmath>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "core/image/metrics.h"
#include "core/render/camera.h"
#include "core/render/wavefront.h"
#include "core/render/whitted.h"

namespace {

using namespace pips;

constexpr int kWidth = 320, kHeight = 240;

/// A 630 x 880 texture of fine stripes and rings: card-sized, beyond the L2 cache.
std::shared_ptr<const Texture> pattern(TextureKind kind) {
    Image img(630, 880);
    for (int y = 0; y < 880; ++y)
        for (int x = 0; x < 630; ++x) {
            float* p = img.pixel(x, y);
            const float r = std::hypot(float(x) - 315.0f, float(y) - 440.0f);
            p[0] = 0.5f + 0.5f * std::sin(r * 0.2f);
            p[1] = float((x / 21 + y / 22) % 2);
            p[2] = 0.5f + 0.5f * std::sin(float(x) * 0.3f);
        }
    return std::make_shared<const Texture>(img, kind);
}

/// A bent 6.3 x 8.8 card of 25 x 30 cells on a table, lit by a point light; with maps, the
/// card has a diffuse decal and a bump map.
World card_world(bool maps) {
    WorldInput w;
    w.name = maps ? "card-textured" : "card-plain";
    Material card, table;
    card.diffuse = {0.9f, 0.9f, 0.85f};
    card.specular = {0.2f, 0.2f, 0.2f};
    card.shininess = 0.3f;
    table.diffuse = {0.1f, 0.4f, 0.15f};
    w.materials = {card, table};
    if (maps) {
        w.material_maps.resize(2);
        w.material_maps[0][TextureSlot::diffuse] = {pattern(TextureKind::colour), false, {}};
        w.material_maps[0][TextureSlot::bump] = {pattern(TextureKind::scalar), false, {}};
        w.material_maps[0].bump_scale = 0.002f;
    }
    const int nx = 25, ny = 30;
    const auto at = [&](int i, int j) {
        const float x = float(i) / nx, y = float(j) / ny;
        const float z = 0.25f * (0.25f * std::fabs(x - 0.5f) + 0.125f * std::fabs(x + y - 1.0f));
        return Vec3{6.3f * x, 8.8f * y, 6.3f * z + 0.03f};
    };
    const Vec3 zero{0, 0, 0};
    const auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c, float sa, float ta, float sb,
                         float tb, float sc, float tc, int m) {
        w.geometry.triangles.push_back({a, b, c});
        w.triangle_material.push_back(m);
        w.surfaces.triangles.push_back(
            triangle_shading(a, b, c, zero, zero, zero, sa, ta, sb, tb, sc, tc));
    };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const float s0 = float(i) / nx, s1 = float(i + 1) / nx;
            const float t0 = float(j) / ny, t1 = float(j + 1) / ny;
            add(at(i, j), at(i + 1, j), at(i + 1, j + 1), s0, t0, s1, t0, s1, t1, 0);
            add(at(i, j), at(i + 1, j + 1), at(i, j + 1), s0, t0, s1, t1, s0, t1, 0);
        }
    add({-20, -20, 0}, {30, -20, 0}, {30, 30, 0}, 0, 0, 1, 0, 1, 1, 1);
    add({-20, -20, 0}, {30, 30, 0}, {-20, 30, 0}, 0, 0, 1, 1, 0, 1, 1);
    w.lights.push_back({{-5, -8, 20}, {1, 1, 1}});
    w.camera = Camera::look_at({3.15f, -6.0f, 9.0f}, {3.15f, 4.4f, 0.0f}, {0, 0, 1}, 0.9f);
    return build_world(std::move(w));
}

RayStream pixel_rays(const Camera& camera) {
    RayStream rays;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
            rays.push(camera_rays<1>(camera, kWidth, kHeight, float(x) + 0.5f, float(y) + 0.5f));
    return rays;
}

Image to_image(const std::vector<Vec3>& colours) {
    Image img(kWidth, kHeight);
    for (std::size_t i = 0; i < colours.size(); ++i)
        for (int k = 0; k < 3; ++k) img.rgb[i * 3 + std::size_t(k)] = colours[i][k];
    return img;
}

void BM_shade_card(benchmark::State& state) {
    const bool maps = state.range(0) != 0;
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const World world = card_world(maps);
    const RayStream rays = pixel_rays(world.camera);
    std::vector<Vec3> out(rays.size());
    WaveCounters counters;
    const WaveSettings settings{2, 1.0f / 256.0f};
    shade_waves(world, rays, settings, out.data(), counters);
    // Check: the one-ray oracle agrees (every 7th pixel), and the maps change the picture.
    WhittedCounters wc;
    double worst = 0;
    for (std::size_t i = 0; i < rays.size(); i += 7) {
        const Ray r = rays.ray(i);
        const Vec3 one = whitted_shade_hit(world, r, world.geometry.intersect1(r), 0, 2, wc);
        for (int k = 0; k < 3; ++k) worst = std::fmax(worst, std::fabs(one[k] - out[i][k]));
    }
    std::vector<Vec3> plain(rays.size());
    if (maps) {
        WaveCounters pc;
        shade_waves(card_world(false), rays, settings, plain.data(), pc);
    }
    if (worst > 1e-4 || (maps && rmse(to_image(out), to_image(plain)) < 0.01)) {
        state.SkipWithError("shading disagrees with the one-ray oracle, or maps changed nothing");
        return;
    }
    for (auto _ : state) {
        WaveCounters c;
        shade_waves(world, rays, settings, out.data(), c);
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["samples/s"] = benchmark::Counter(
        double(rays.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
}

/// A floor under a 2 x 2 area light and an opaque bar between them: a wide penumbra.
World penumbra_world() {
    WorldInput w;
    w.name = "penumbra";
    Material floor, bar;
    floor.ambient = bar.ambient = {0, 0, 0};
    floor.diffuse = {1, 1, 1};
    w.materials = {floor, bar};
    const float s = 10.0f;
    w.geometry.triangles = {{{-s, 0, -s}, {-s, 0, s}, {s, 0, s}},
                            {{-s, 0, -s}, {s, 0, s}, {s, 0, -s}},
                            {{-0.6f, 1.5f, -s}, {-0.6f, 1.5f, s}, {0.6f, 1.5f, s}},
                            {{-0.6f, 1.5f, -s}, {0.6f, 1.5f, s}, {0.6f, 1.5f, -s}}};
    w.triangle_material = {0, 0, 1, 1};
    Light area{{-1, 4, -1}, {2, 2, 2}, Light::Kind::area};
    area.edge_u = {2, 0, 0}, area.edge_v = {0, 0, 2};
    w.lights = {area};
    w.camera = Camera::look_at({0, 6, 3}, {0, 0, 0}, {0, 1, 0}, 1.2f);
    return build_world(std::move(w));
}

struct ShadowRun {
    Image image;
    std::uint64_t shadow_rays = 0;
};

ShadowRun shadow_run(const World& world, const RayStream& rays, int samples, int refine,
                     ShadowRule rule) {
    std::vector<Vec3> out(rays.size());
    WaveCounters c;
    shade_waves(world, rays, {0, 1.0f, samples, refine, rule}, out.data(), c);
    return {to_image(out), c.shadow};
}

const Image& penumbra_reference() {
    static const Image reference = [] {
        const World world = penumbra_world();
        return shadow_run(world, pixel_rays(world.camera), 1024, 1, ShadowRule::seed).image;
    }();
    return reference;
}

/// range(0): shadow samples (a square), range(1): refinement (1: fixed count), range(2): the
/// rule (0: seed, 1: corners); WaveSettings::shadow_samples says what the first two mean.
void BM_area_shadows(benchmark::State& state) {
    const int samples = int(state.range(0)), refine = int(state.range(1));
    const ShadowRule rule = state.range(2) ? ShadowRule::corners : ShadowRule::seed;
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const World world = penumbra_world();
    const RayStream rays = pixel_rays(world.camera);
    const ShadowRun check = shadow_run(world, rays, samples, refine, rule);
    const Image& reference = penumbra_reference();
    const float* lit = check.image.pixel(2, kHeight / 2);
    if (lit[0] <= 0.0f || check.shadow_rays == 0) {
        state.SkipWithError("blank penumbra image");
        return;
    }
    for (auto _ : state) {
        ShadowRun r = shadow_run(world, rays, samples, refine, rule);
        benchmark::DoNotOptimize(r.image.rgb.data());
    }
    state.counters["rmse"] = rmse(check.image, reference);
    state.counters["shadow_rays_per_pixel"] = double(check.shadow_rays) / double(rays.size());
    state.counters["shadow_rays/s"] = benchmark::Counter(
        double(check.shadow_rays) * double(state.iterations()), benchmark::Counter::kIsRate);
}

} // namespace

BENCHMARK(BM_shade_card)->Name("shading/card/maps")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_area_shadows)
    ->Name("shading/area_shadows/samples_refine_rule")
    ->Args({64, 4, 1}) // the corners rule (the default): corners and 4, 64 in the penumbra
    ->Args({64, 8, 1}) // corners and 1, 64 in the penumbra
    ->Args({9, 2, 0})  // the seed's rule: 9, and 36 more in the penumbra
    ->Args({16, 2, 0}) // 16, and 64 more
    ->Args({36, 1, 0}) // fixed 36
    ->Args({49, 1, 0}) // fixed 49 (the nearest square to the seed's 45)
    ->Args({9, 1, 0})  // fixed 9
    ->Unit(benchmark::kMillisecond);
