#include "core/render/wavefront.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/math/offset.h"
#include "core/render/light.h"
#include "core/render/optics.h"

namespace pips {

namespace {

/// Transparent surfaces a shadow ray passes through at most (then it counts as blocked).
constexpr int kMaxShadowSurfaces = 16;

/// A wave's rays: the ray, which sample it belongs to, and the weight the sample sees it with.
struct Wave {
    RayStream rays;
    std::vector<std::uint32_t> owner;
    std::vector<Vec3> weight;

    void clear() { rays.clear(), owner.clear(), weight.clear(); }
    void push(const Ray& r, std::uint32_t o, const Vec3& w) {
        rays.push(r), owner.push_back(o), weight.push_back(w);
    }
};

/// Per thread, reused call after call: the buffers of the waves, so a batch allocates nothing.
struct Scratch {
    Wave current, next;
    std::vector<Wave> shadow; ///< one per light; weight holds the light's unshadowed term
    Wave through;             ///< shadow rays going on past transparent surfaces
    HitStream hits;
    std::vector<std::uint8_t> blocked;
};

} // namespace

void shade_waves(const World& world, const RayStream& camera, const WaveSettings& settings,
                 Vec3* out, WaveCounters& counters) {
    const int max_depth = settings.max_depth;
    const bool transparent_scene =
        std::any_of(world.materials.begin(), world.materials.end(),
                    [](const Material& m) { return m.transparency > 0.0f; });
    thread_local Scratch scratch;
    const std::size_t n = camera.size(), lights = world.lights.size();
    std::fill(out, out + n, Vec3{0, 0, 0});
    Wave& wave = scratch.current;
    wave.clear();
    for (std::size_t i = 0; i < n; ++i) wave.push(camera.ray(i), std::uint32_t(i), Vec3{1, 1, 1});
    // One shadow stream per light: rays to one point from neighbouring samples make coherent
    // packets, rays to two lights in turn would not (mixed octants).
    scratch.shadow.resize(lights);
    HitStream& hits = scratch.hits;
    for (int depth = 0; depth <= max_depth && wave.rays.size() > 0; ++depth) {
        world.geometry.intersect(wave.rays, hits);
        for (Wave& s : scratch.shadow) s.clear();
        Wave& next = scratch.next;
        next.clear();
        for (std::size_t i = 0; i < wave.rays.size(); ++i) {
            const Vec3& w = wave.weight[i];
            Vec3& colour = out[wave.owner[i]];
            if (hits.prim[i] < 0) {
                colour += w * world.background;
                continue;
            }
            Hit hit;
            hit.t = hits.t[i], hit.prim = hits.prim[i], hit.kind = hits.kind[i];
            hit.ng = {hits.ngx[i], hits.ngy[i], hits.ngz[i]};
            const Ray ray = wave.rays.ray(i);
            const Material& m = world.materials[std::size_t(world.material_of(hit))];
            // The geometric normal, turned toward the viewer: both faces of a surface are lit.
            const bool leaving = dot(hit.ng, ray.dir) > 0.0f; // from inside a solid, outward
            const Vec3 nrm = leaving ? -hit.ng : hit.ng;
            const Vec3 point = ray.at(hit.t);
            const Vec3 origin = offset_ray_origin<1>(point, nrm);
            const Vec3 view = normalize(-ray.dir);
            const float opaque = 1.0f - m.transparency;
            colour += w * m.emissive;
            const Vec3 wl = w * opaque; // the weight of the local terms
            colour += wl * (m.ambient * world.ambient_light);
            const float exponent = std::max(1.0f, 128.0f * m.shininess);
            const bool specular = max_component(m.specular) > 0.0f;
            for (std::size_t j = 0; j < lights; ++j) {
                const Light& light = world.lights[j];
                const Ray to_light = shadow_ray(light, origin);
                if (dot(nrm, to_light.dir) <= 0.0f) continue;
                const Vec3 l = normalize(to_light.dir);
                const Vec3 arriving = light_arriving(light, l);
                if (max_component(arriving) <= 0.0f) continue;
                Vec3 seen = m.diffuse * arriving * dot(nrm, l);
                const float n_dot_h = dot(nrm, normalize(l + view));
                if (specular && n_dot_h > 0.0f)
                    seen += m.specular * arriving * std::pow(n_dot_h, exponent);
                if (opaque > 0.0f) scratch.shadow[j].push(to_light, wave.owner[i], wl * seen);
            }
            if (depth >= max_depth) continue;
            Vec3 mirror = w * m.mirror_weight();
            if (m.transparency > 0.0f) {
                // Snell: eta = n_from / n_to, the solid's index inside, 1 outside.
                const float eta = leaving ? m.ior : 1.0f / m.ior;
                const Vec3 wt = w * m.transparency;
                Vec3 t;
                if (!refract(normalize(ray.dir), nrm, eta, t)) {
                    mirror += wt; // total internal reflection
                } else if (max_component(wt) > settings.cutoff) {
                    next.push(Ray{offset_ray_origin<1>(point, -nrm), t, 0.0f, kInf}, wave.owner[i],
                              wt);
                    ++counters.refraction;
                }
            }
            if (max_component(mirror) > settings.cutoff) {
                next.push(Ray{origin, reflect(ray.dir, nrm), 0.0f, kInf}, wave.owner[i], mirror);
                ++counters.reflection;
            }
        }
        for (std::size_t j = 0; j < lights; ++j) {
            Wave& s = scratch.shadow[j];
            counters.shadow += s.rays.size();
            if (!transparent_scene) {
                world.geometry.occluded(s.rays, scratch.blocked);
                for (std::size_t i = 0; i < s.rays.size(); ++i)
                    if (!scratch.blocked[i]) out[s.owner[i]] += s.weight[i];
                continue;
            }
            // Through transparent surfaces: closest hits, each transparent one passing the
            // light on attenuated by its transparency and tinted by its diffuse colour, until
            // the light or an opaque surface.
            Wave& through = scratch.through;
            for (int pass = 0; s.rays.size() > 0; ++pass) {
                world.geometry.intersect(s.rays, hits);
                through.clear();
                for (std::size_t i = 0; i < s.rays.size(); ++i) {
                    if (hits.prim[i] < 0) {
                        out[s.owner[i]] += s.weight[i];
                        continue;
                    }
                    Hit hit;
                    hit.prim = hits.prim[i], hit.kind = hits.kind[i];
                    const Material& m = world.materials[std::size_t(world.material_of(hit))];
                    const Vec3 passed = s.weight[i] * (m.diffuse * m.transparency);
                    if (m.transparency <= 0.0f || pass >= kMaxShadowSurfaces ||
                        max_component(passed) <= 0.0f)
                        continue;
                    const Ray r = s.rays.ray(i);
                    const Vec3 ng{hits.ngx[i], hits.ngy[i], hits.ngz[i]};
                    // Just past the surface, on the far side from where the ray came.
                    const Vec3 beyond = dot(ng, r.dir) > 0.0f ? ng : -ng;
                    const Vec3 o = offset_ray_origin<1>(r.at(hits.t[i]), beyond);
                    through.push(shadow_ray(world.lights[j], o), s.owner[i], passed);
                    ++counters.shadow;
                }
                std::swap(s, through);
            }
        }
        std::swap(scratch.current, scratch.next);
    }
}

} // namespace pips
