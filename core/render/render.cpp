#include "core/render/render.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/render/camera.h"
#include "core/render/wavefront.h"
#include "core/shading/shading_point.h"

namespace pips {

const std::vector<std::string>& render_aov_names() {
    static const std::vector<std::string> names = {"spp", "depth", "normal", "albedo", "cost"};
    return names;
}

void add_centre_aovs(const World& world, Image& image, bool want_depth, bool want_normal,
                     bool want_albedo, bool want_cost) {
    if (!(want_depth || want_normal || want_albedo || want_cost)) return;
    const int w = image.width, h = image.height;
    float* depth = want_depth ? image.add_channel("depth").data() : nullptr;
    float* normal[3] = {nullptr, nullptr, nullptr};
    if (want_normal) {
        normal[0] = image.add_channel("normal.X").data();
        normal[1] = image.add_channel("normal.Y").data();
        normal[2] = image.add_channel("normal.Z").data();
    }
    float* albedo[3] = {nullptr, nullptr, nullptr};
    if (want_albedo) {
        albedo[0] = image.add_channel("albedo.R").data();
        albedo[1] = image.add_channel("albedo.G").data();
        albedo[2] = image.add_channel("albedo.B").data();
    }
    float* cost = want_cost ? image.add_channel("cost").data() : nullptr;
    tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            const Ray centre = camera_rays<1>(world.camera, w, h, float(x) + 0.5f, float(y) + 0.5f);
            const Hit hit = world.geometry.intersect1(centre);
            const bool found = hit.prim >= 0;
            const Vec3 ng = found && dot(hit.ng, centre.dir) > 0.0f ? -hit.ng : hit.ng;
            const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
            // 0 where nothing is hit, as the normal and the albedo: an image holds no inf.
            if (depth) depth[i] = found ? hit.t : 0.0f;
            for (int k = 0; k < 3 && normal[0]; ++k) normal[k][i] = found ? ng[k] : 0.0f;
            if (albedo[0]) {
                const Vec3 a = found ? shading_point(world, hit, centre.at(hit.t)).material.diffuse
                                     : Vec3{0, 0, 0};
                for (int k = 0; k < 3; ++k) albedo[k][i] = a[k];
            }
            if (cost) {
                const bvh::TraversalStats t = world.geometry.count1(centre);
                cost[i] = float(t.node_visits + t.prim_tests);
            }
        }
    });
}

void shade_batch(const World& world, const RenderSettings& settings, const float* x, const float* y,
                 std::size_t n, float cell, Shaded* out, WaveCounters& counters) {
    // A batch arrives in 4x4 blocks of cells, so each run of W camera rays is a coherent
    // packet; shadow and mirror rays follow as streams of packets too (shade_waves).
    // Texture filtering: a sample stands for its region, but for at most a pixel (a sample
    // kept from a coarse level ends up as one of the pixel's samples).
    const int w = settings.sampling.width, h = settings.sampling.height;
    const float pixel_angle = 2.0f * std::tan(0.5f * world.camera.height_angle) / float(h);
    RayStream camera;
    camera.reserve(n);
    for (std::size_t i = 0; i < n; ++i) camera.push(camera_rays<1>(world.camera, w, h, x[i], y[i]));
    WaveSettings ws{settings.max_depth, settings.cutoff, settings.shadow_samples,
                    settings.shadow_refine, settings.shadow_rule};
    ws.schlick = settings.schlick;
    ws.log = settings.ray_log;
    if (settings.filter_textures) ws.cone_spread = std::min(cell, 1.0f) * pixel_angle;
    // Texture lookups filter a sample's region around its centre (a cell of the sampler's grid,
    // at most a pixel, which a coarse level's sample ends up standing for).
    thread_local std::vector<Vec3> aim;
    aim.clear();
    if (ws.cone_spread > 0.0f) {
        const float region = std::min(cell, 1.0f);
        const auto centre = [region](float v, int size) {
            return std::min((std::floor(v / region) + 0.5f) * region, float(size) - 0.5f * region);
        };
        for (std::size_t i = 0; i < n; ++i)
            aim.push_back(camera_rays<1>(world.camera, w, h, centre(x[i], w), centre(y[i], h)).dir);
    }
    // The error rule's view of each sample (Shaded::plain): its colour with the first
    // surface's diffuse map pulled halfway to the map's mean. Only part of a colour scales with
    // the diffuse map (not the specular, mirror or untextured ambient terms), so dividing the
    // whole map out overcorrects: a grain that the lookup has already averaged over the sample's
    // region would show again, inverted (docs/cli.md, "Sampling").
    constexpr float kPlainShare = 0.5f;
    thread_local std::vector<Vec3> colour, plain;
    colour.resize(n), plain.resize(n);
    shade_waves(world, camera, ws, colour.data(), counters, aim.empty() ? nullptr : aim.data(),
                plain.data());
    for (std::size_t i = 0; i < n; ++i)
        out[i] = {colour[i],
                  colour[i] * (Vec3{1, 1, 1} + (plain[i] - Vec3{1, 1, 1}) * kPlainShare)};
}

Image render(const World& world, const RenderSettings& settings, RenderReport* report,
             const LevelImage& on_level, const SampleProgress& progress) {
    check_adaptive_settings(settings.sampling);
    bool want_spp = false, want_depth = false, want_normal = false, want_albedo = false,
         want_cost = false;
    for (const std::string& aov : settings.aovs) {
        if (aov == "spp")
            want_spp = true;
        else if (aov == "depth")
            want_depth = true;
        else if (aov == "normal")
            want_normal = true;
        else if (aov == "albedo")
            want_albedo = true;
        else if (aov == "cost")
            want_cost = true;
        else
            throw Error("unknown AOV '" + aov + "' (known: spp, depth, normal, albedo, cost)");
    }
    const auto start = std::chrono::steady_clock::now();
    std::atomic<std::uint64_t> shadow{0}, reflection{0}, refraction{0}, shading_ns{0}, batches{0};
    const ShadeSamples shade = [&](const float* x, const float* y, std::size_t n, float cell,
                                   Shaded* out) {
        const auto t0 = std::chrono::steady_clock::now();
        WaveCounters counters;
        shade_batch(world, settings, x, y, n, cell, out, counters);
        shadow += counters.shadow;
        reflection += counters.reflection;
        refraction += counters.refraction;
        ++batches;
        shading_ns += std::uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now() - t0)
                                        .count());
    };
    // The sampler reports samples; the rays so far are the camera rays (one per sample) and the
    // counters the batches shaded here have added (those of batches shaded elsewhere arrive
    // after the last level), over the time since `start`, the summary's clock.
    const SampleProgress with_rays = [&](const SamplingProgress& p) {
        SamplingProgress q = p;
        q.rays = p.samples + shadow + reflection + refraction;
        q.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        progress(q);
    };
    AdaptiveResult result =
        render_adaptive(settings.sampling, shade, on_level, progress ? with_rays : SampleProgress{},
                        settings.offload ? &settings.offload->remote : nullptr);
    if (settings.offload && settings.offload->counters) {
        const WaveCounters elsewhere = settings.offload->counters();
        shadow += elsewhere.shadow;
        reflection += elsewhere.reflection;
        refraction += elsewhere.refraction;
    }
    Image image = std::move(result.image);
    const std::size_t pixels = image.pixel_count();
    if (want_spp) {
        std::vector<float>& spp = image.add_channel("spp");
        for (std::size_t i = 0; i < pixels; ++i) spp[i] = float(result.samples_in_pixel[i]);
    }
    add_centre_aovs(world, image, want_depth, want_normal, want_albedo, want_cost);
    if (report) {
        report->camera_rays = result.samples;
        report->shadow_rays = shadow;
        report->reflection_rays = reflection;
        report->refraction_rays = refraction;
        report->shading_seconds = double(shading_ns) * 1e-9;
        report->batches = batches;
        report->samples = result.samples;
        report->levels = result.levels;
        std::uint64_t total = 0;
        std::uint32_t most = 0;
        report->spp_histogram.assign(kSppBins, 0);
        for (std::uint32_t n : result.samples_in_pixel) {
            total += n, most = std::max(most, n);
            int bin = 0;
            while (bin + 1 < kSppBins && n > (1u << (2 * bin))) ++bin;
            ++report->spp_histogram[std::size_t(bin)];
        }
        report->mean_spp = pixels ? double(total) / double(pixels) : 0.0;
        report->max_spp = most;
        report->seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    return image;
}

} // namespace pips
