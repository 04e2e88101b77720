#include "core/render/whitted.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/math/offset.h"
#include "core/render/light.h"
#include "core/render/render.h"
#include "core/shading/shading_point.h"

namespace pips {

namespace {

constexpr int kTile = 16;

using Counters = WhittedCounters;

Vec3 shade(const World& world, const Ray& ray, int depth, int max_depth, Counters& counters);

} // namespace

Vec3 whitted_shade_hit(const World& world, const Ray& ray, const Hit& hit, int depth, int max_depth,
                       WhittedCounters& counters) {
    if (hit.prim < 0) return world.background;
    const Vec3 p = ray.at(hit.t);
    const ShadingPoint sp = shading_point(world, hit, p);
    const Material& m = sp.material;
    // Both faces of a surface are lit: the normals turned toward the viewer, the geometric one
    // deciding which side that is.
    const bool back = dot(hit.ng, ray.dir) > 0.0f;
    const Vec3 n = back ? -sp.normal : sp.normal;
    const Vec3 origin = offset_hit_point(ray, hit.t, back ? -hit.ng : hit.ng);
    const Vec3 view = normalize(-ray.dir);
    Vec3 colour = m.emissive + m.ambient * world.ambient_light;
    for (const Light& light : world.lights) {
        const Ray to_light = shadow_ray(light, origin);
        if (dot(n, to_light.dir) <= 0.0f) continue;
        const Vec3 l = normalize_scaled<1>(to_light.dir); // |d|^2 overflows for lights 1e20 away
        const Vec3 arriving = light_arriving(light, l);
        if (max_component(arriving) <= 0.0f) continue;
        ++counters.shadow;
        if (world.geometry.occluded1(to_light)) continue;
        colour += phong(m, n, l, view, arriving);
    }
    if (depth < max_depth && max_component(m.specular) > 1.0f / 256.0f) {
        const Vec3 d = ray.dir - n * (2.0f * dot(ray.dir, n));
        ++counters.reflection;
        colour +=
            m.specular * shade(world, Ray{origin, d, 0.0f, kInf}, depth + 1, max_depth, counters);
    }
    return colour;
}

namespace {

Vec3 shade(const World& world, const Ray& ray, int depth, int max_depth, Counters& counters) {
    return whitted_shade_hit(world, ray, world.geometry.intersect1(ray), depth, max_depth,
                             counters);
}

} // namespace

const std::vector<std::string>& whitted_aov_names() {
    static const std::vector<std::string> names = {"depth", "normal"};
    return names;
}

Image render_whitted(const World& world, const WhittedSettings& settings, RenderStats* stats) {
    if (settings.width < 1 || settings.height < 1)
        throw Error("image size must be at least 1x1, got " + std::to_string(settings.width) + "x" +
                    std::to_string(settings.height));
    bool want_depth = false, want_normal = false;
    for (const std::string& aov : settings.aovs) {
        if (aov == "depth")
            want_depth = true;
        else if (aov == "normal")
            want_normal = true;
        else
            throw Error("unknown AOV '" + aov + "' (known: depth, normal)");
    }
    const auto start = std::chrono::steady_clock::now();
    const int w = settings.width, h = settings.height;
    const int n = std::max(1, settings.samples_per_side);
    Image image(w, h);
    std::atomic<std::uint64_t> shadow_rays{0}, reflection_rays{0};
    tbb::parallel_for(
        tbb::blocked_range2d<int>(0, h, kTile, 0, w, kTile),
        [&](const tbb::blocked_range2d<int>& tile) {
            Counters counters;
            for (int y = tile.rows().begin(); y < tile.rows().end(); ++y) {
                for (int x = tile.cols().begin(); x < tile.cols().end(); ++x) {
                    Vec3 sum{0, 0, 0};
                    for (int sy = 0; sy < n; ++sy) {
                        for (int sx = 0; sx < n; ++sx) {
                            const float px = float(x) + (float(sx) + 0.5f) / float(n);
                            const float py = float(y) + (float(sy) + 0.5f) / float(n);
                            const Ray ray = camera_rays<1>(world.camera, w, h, px, py);
                            sum += shade(world, ray, 0, settings.max_depth, counters);
                        }
                    }
                    float* out = image.pixel(x, y);
                    const float scale = 1.0f / float(n * n);
                    out[0] = sum.x * scale, out[1] = sum.y * scale, out[2] = sum.z * scale;
                }
            }
            shadow_rays += counters.shadow;
            reflection_rays += counters.reflection;
        },
        tbb::simple_partitioner());
    add_centre_aovs(world, image, want_depth, want_normal, false, false);
    if (stats) {
        stats->camera_rays = std::uint64_t(w) * std::uint64_t(h) * std::uint64_t(n * n);
        stats->shadow_rays = shadow_rays;
        stats->reflection_rays = reflection_rays;
        stats->seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    return image;
}

} // namespace pips
