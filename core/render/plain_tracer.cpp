#include "core/render/plain_tracer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/geometry/sphere.h"
#include "core/geometry/triangle.h"
#include "core/math/offset.h"

namespace pips {

namespace {

constexpr int kTile = 16;

struct Counters {
    std::uint64_t shadow = 0;
    std::uint64_t reflection = 0;
};

bool occluded(const World& world, const Ray& ray) {
    const TriangleRay<1> tri_ray(ray);
    for (const Triangle& t : world.triangles) {
        if (intersect_triangle<1>(tri_ray, true, t.v0, t.v1, t.v2).hit) return true;
    }
    for (const Sphere& s : world.spheres) {
        const SphereSpan<1> span = intersect_sphere<1>(ray, s.centre, s.radius);
        if (!span.hit) continue;
        if ((span.t0 > ray.tmin && span.t0 <= ray.tmax) ||
            (span.t1 > ray.tmin && span.t1 <= ray.tmax))
            return true;
    }
    return false;
}

Vec3 shade(const World& world, const Ray& ray, int depth, int max_depth, Counters& counters) {
    const PlainHit hit = trace_plain(world, ray);
    if (!hit.hit) return world.background;
    const Material& m = world.materials[std::size_t(hit.material)];
    const Vec3 p = ray.at(hit.t);
    const Vec3 origin = offset_ray_origin<1>(p, hit.normal);
    const Vec3 view = normalize(-ray.dir);
    Vec3 colour = m.emissive + m.ambient * world.ambient_light;
    const float exponent = std::max(1.0f, 128.0f * m.shininess);
    for (const PointLight& light : world.lights) {
        const Vec3 to_light = light.position - origin;
        const float n_dot_l = dot(hit.normal, to_light);
        if (n_dot_l <= 0.0f) continue;
        ++counters.shadow;
        if (occluded(world, Ray{origin, to_light, 0.0f, 1.0f})) continue;
        const Vec3 l = normalize(to_light);
        colour += m.diffuse * light.intensity * dot(hit.normal, l);
        const float n_dot_h = dot(hit.normal, normalize(l + view));
        if (n_dot_h > 0.0f && (m.specular.x > 0 || m.specular.y > 0 || m.specular.z > 0))
            colour += m.specular * light.intensity * std::pow(n_dot_h, exponent);
    }
    if (depth < max_depth && max_component(m.specular) > 1.0f / 256.0f) {
        const Vec3 d = ray.dir - hit.normal * (2.0f * dot(ray.dir, hit.normal));
        ++counters.reflection;
        colour +=
            m.specular * shade(world, Ray{origin, d, 0.0f, kInf}, depth + 1, max_depth, counters);
    }
    return colour;
}

} // namespace

const std::vector<std::string>& plain_aov_names() {
    static const std::vector<std::string> names = {"depth", "normal"};
    return names;
}

PlainHit trace_plain(const World& world, const Ray& ray) {
    PlainHit best;
    Ray r = ray;
    const TriangleRay<1> tri_ray0(ray);
    for (const Triangle& t : world.triangles) {
        TriangleRay<1> tri_ray = tri_ray0;
        tri_ray.tmax = r.tmax;
        const TriangleHit<1> h = intersect_triangle<1>(tri_ray, true, t.v0, t.v1, t.v2);
        if (!h.hit) continue;
        r.tmax = h.t;
        best = {true, h.t, normalize(cross(t.v1 - t.v0, t.v2 - t.v0)), t.material};
    }
    for (const Sphere& s : world.spheres) {
        const SphereSpan<1> span = intersect_sphere<1>(r, s.centre, s.radius);
        if (!span.hit) continue;
        const float t = (span.t0 > r.tmin) ? span.t0 : span.t1;
        if (!(t > r.tmin && t <= r.tmax)) continue;
        r.tmax = t;
        best = {true, t, normalize(r.at(t) - s.centre), s.material};
    }
    if (best.hit && dot(best.normal, ray.dir) > 0.0f) best.normal = -best.normal;
    return best;
}

Image render_plain(const World& world, const PlainSettings& settings, RenderStats* stats) {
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
    float* depth = want_depth ? image.add_channel("depth").data() : nullptr;
    float* normal[3] = {nullptr, nullptr, nullptr};
    if (want_normal) {
        normal[0] = image.add_channel("normal.X").data();
        normal[1] = image.add_channel("normal.Y").data();
        normal[2] = image.add_channel("normal.Z").data();
    }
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
                    if (depth || normal[0]) {
                        const Ray centre =
                            camera_rays<1>(world.camera, w, h, float(x) + 0.5f, float(y) + 0.5f);
                        const PlainHit hit = trace_plain(world, centre);
                        const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
                        // Depth along the view axis (camera rays have unit forward component).
                        if (depth) depth[i] = hit.hit ? hit.t : kInf;
                        for (int k = 0; k < 3 && normal[0]; ++k)
                            normal[k][i] = hit.hit ? hit.normal[k] : 0.0f;
                    }
                }
            }
            shadow_rays += counters.shadow;
            reflection_rays += counters.reflection;
        },
        tbb::simple_partitioner());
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
