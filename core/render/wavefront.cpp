#include "core/render/wavefront.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "core/math/offset.h"
#include "core/render/light.h"
#include "core/render/light_points.h"
#include "core/render/optics.h"
#include "core/render/ray_log.h"
#include "core/render/sample_hash.h"

namespace pips {

namespace {

/// Transparent surfaces a shadow ray passes through at most (then it counts as blocked).
constexpr int kMaxShadowSurfaces = 16;

/// Area lights: shading points whose path weight is below this in every channel send one shadow
/// ray instead of the rule's 8 or 68 (corners) or 9 or 45 (seed); see shade_area_lights.
constexpr float kWeakPath = 0.25f;

/// A wave's rays: the ray, which sample it belongs to, and the weight the sample sees it with.
struct Wave {
    RayStream rays;
    std::vector<std::uint32_t> owner;
    std::vector<Vec3> weight;
    std::vector<float> cone; ///< width of the ray's cone at its origin (world units)

    void clear() { rays.clear(), owner.clear(), weight.clear(), cone.clear(); }
    void push(const Ray& r, std::uint32_t o, const Vec3& w, float c = 0.0f) {
        rays.push(r), owner.push_back(o), weight.push_back(w), cone.push_back(c);
    }
};

/// Per thread, reused call after call: the buffers of the waves, so a batch allocates nothing.
/// A shading point waiting for an area light's shadow rays.
struct AreaPoint {
    Vec3 origin, normal, view, weight;
    std::uint32_t light, owner;
    const Material* material; ///< the hit's material, maps applied (alive for the wave)
};

struct Scratch {
    std::vector<AreaPoint> area_points;
    RayStream area_rays;
    std::vector<std::uint32_t> area_of;                ///< the area point of each area ray
    std::vector<Vec3> area_seen;                       ///< each area ray's unshadowed term
    std::vector<Vec3> area_sum;                        ///< per point: terms of visible rays
    std::vector<std::uint32_t> area_hit, area_rays_of; ///< per point: visible rays, all rays
    Wave current, next;
    std::vector<Wave> shadow; ///< one per light; weight holds the light's unshadowed term
    RayStream through;        ///< shadow rays going on past transparent surfaces
    RayStream redo_rays;      ///< shadow rays that transmittance_by_hits traces
    std::vector<std::uint32_t> through_of;  ///< the original shadow ray of each
    std::vector<Vec3> transmitted;          ///< per shadow ray: the light that gets through
    std::vector<Vec3> area_first;           ///< per area point: its first traced ray's light
    std::vector<std::uint8_t> area_differs; ///< per area point: its rays disagree
    HitStream hits;
    std::vector<std::uint8_t> blocked;
    /// Per ray of the current wave: its material (maps applied) and shading normal.
    std::vector<const Material*> material;
    std::vector<Vec3> normal;
    std::vector<float> cone_width; ///< the ray cone's width at the hit (secondary rays start so)
    MapBatch mapped;               ///< the wave's hits on mapped materials
    std::vector<std::uint32_t> mapped_of; ///< the wave ray of each mapped entry
};

} // namespace

/// Shadow rays for one pass of n x n jittered cells over the light, for the area points listed
/// in `points` (indices into scratch.area_points).
void push_area_rays(const World& world, Scratch& sc, const std::vector<std::uint32_t>& points,
                    int n, int pass) {
    for (const std::uint32_t a : points) {
        const AreaPoint& p = sc.area_points[a];
        const Light& light = world.lights[p.light];
        const Material& m = *p.material;
        // Only its sign is used: the direction, which does not overflow for huge lights.
        const Vec3 front = cross_direction(light.edge_u, light.edge_v);
        // Jitter from the point itself, so it does not depend on batches or threads.
        std::uint32_t bits[3];
        std::memcpy(bits, &p.origin, sizeof bits);
        const std::uint64_t key = std::uint64_t(bits[0]) << 32 | bits[1];
        for (int cy = 0; cy < n; ++cy)
            for (int cx = 0; cx < n; ++cx) {
                const std::uint64_t cell = std::uint64_t(pass) << 40 | std::uint64_t(cy * n + cx);
                const float s =
                    (float(cx) + hash_uniform(key, bits[2], cell, p.light * 2)) / float(n);
                const float t =
                    (float(cy) + hash_uniform(key, bits[2], cell, p.light * 2 + 1)) / float(n);
                const Vec3 to = area_point(light, s, t) - p.origin;
                sc.area_rays_of[a] += 1;
                // Behind the point's surface or the light's back: this ray sees nothing.
                if (dot(p.normal, to) <= 0.0f || dot(front, to) >= 0.0f) continue;
                const Vec3 seen = phong(m, p.normal, normalize_scaled(to), p.view, light.intensity);
                // Short of the light's own surface, which may be geometry too.
                sc.area_rays.push(Ray{p.origin, to, 0.0f, 1.0f - 1e-4f});
                sc.area_of.push_back(a);
                sc.area_seen.push_back(seen);
            }
    }
}

/// Transmittance surface by surface: closest hits, each transparent surface passing the light on
/// attenuated and tinted, until the light or an opaque surface (at most kMaxShadowSurfaces).
/// For the rays Geometry::transmit leaves to its caller; sc.transmitted[of[i]] is multiplied.
void transmittance_by_hits(const World& world, const RayStream& rays, std::vector<std::uint32_t> of,
                           Scratch& sc, WaveCounters& counters) {
    const RayStream* current = &rays;
    std::vector<std::uint32_t> next_of;
    RayStream pending;
    for (int pass = 0; current->size() > 0; ++pass) {
        world.geometry.intersect(*current, sc.hits);
        sc.through.clear(), next_of.clear();
        for (std::size_t i = 0; i < current->size(); ++i) {
            if (sc.hits.prim[i] < 0) continue; // reached the light: keeps what it carries
            Vec3& carried = sc.transmitted[of[i]];
            Hit hit;
            hit.prim = sc.hits.prim[i], hit.kind = sc.hits.kind[i];
            const Material& m = world.materials[std::size_t(world.material_of(hit))];
            carried = carried * m.passed();
            if (pass >= kMaxShadowSurfaces || max_component(carried) <= 0.0f) {
                carried = {0, 0, 0};
                continue;
            }
            const Ray r = current->ray(i);
            const float th = sc.hits.t[i];
            const Vec3 ng{sc.hits.ngx[i], sc.hits.ngy[i], sc.hits.ngz[i]};
            // Just past the surface, on the far side from where the ray came; the rest of the
            // segment.
            const Vec3 beyond = dot(ng, r.dir) > 0.0f ? ng : -ng;
            sc.through.push(Ray{offset_hit_point(r, th, beyond), r.dir, 0.0f, r.tmax - th});
            next_of.push_back(of[i]);
            ++counters.shadow;
        }
        std::swap(pending, sc.through);
        std::swap(of, next_of);
        current = &pending;
    }
}

/// What fraction of the light gets through along each shadow ray of `rays` (each ray a segment
/// to the light): 0 where an opaque surface blocks it, else the product of the transparency times
/// the filter colour of every transparent surface it passes. In scenes without transparent
/// materials, the any-hit kernel alone; with them, one traversal that multiplies as it goes
/// (Geometry::transmit: a CSG solid's surfaces from one evaluation), and surface by surface
/// the rays it leaves (transparent triangles or shapes outside CSG, incoherent packets).
void transmittance(const World& world, bool transparent_scene, const RayStream& rays, Scratch& sc,
                   WaveCounters& counters, RayLog* log) {
    const std::size_t n = rays.size();
    if (log) log->record(RayLog::Kind::shadow, rays);
    counters.shadow += n;
    if (!transparent_scene) {
        sc.transmitted.assign(n, Vec3{0, 0, 0});
        world.geometry.occluded(rays, sc.blocked);
        for (std::size_t i = 0; i < n; ++i)
            if (!sc.blocked[i]) sc.transmitted[i] = {1, 1, 1};
        return;
    }
    world.geometry.transmit(rays, sc.transmitted, sc.blocked);
    sc.transmitted.resize(n);
    std::vector<std::uint32_t> of;
    sc.redo_rays.clear();
    for (std::size_t i = 0; i < n; ++i)
        if (sc.blocked[i]) {
            sc.transmitted[i] = {1, 1, 1};
            sc.redo_rays.push(rays.ray(i));
            of.push_back(std::uint32_t(i));
        }
    if (!of.empty()) transmittance_by_hits(world, sc.redo_rays, std::move(of), sc, counters);
}

/// Traces the pushed area-light shadow rays and adds what gets through per point; a point's
/// rays that carry different light (some blocked, some not, or through different thicknesses)
/// mark it as in the penumbra.
void trace_area_rays(const World& world, bool transparent_scene, Scratch& sc, RayLog* log,
                     WaveCounters& counters) {
    transmittance(world, transparent_scene, sc.area_rays, sc, counters, log);
    for (std::size_t i = 0; i < sc.area_rays.size(); ++i) {
        const std::uint32_t a = sc.area_of[i];
        const Vec3& tr = sc.transmitted[i];
        if (sc.area_first[a].x < 0.0f) // the point's first ray
            sc.area_first[a] = tr;
        else if (tr.x != sc.area_first[a].x || tr.y != sc.area_first[a].y ||
                 tr.z != sc.area_first[a].z)
            sc.area_differs[a] = 1;
        if (max_component(tr) <= 0.0f) continue;
        sc.area_sum[a] += sc.area_seen[i] * tr;
        ++sc.area_hit[a];
    }
    sc.area_rays.clear(), sc.area_of.clear(), sc.area_seen.clear();
}

/// The scramble of an area point's Sobol set, hashed from the point itself (as the seed rule's
/// jitter) so that it depends on neither batch nor thread.
LightSeeds light_seeds(const AreaPoint& p) {
    std::uint32_t bits[3];
    std::memcpy(bits, &p.origin, sizeof bits);
    const std::uint64_t key = std::uint64_t(bits[0]) << 32 | bits[1];
    const std::uint64_t h = hash4(key, bits[2], p.light, 0x50b01);
    return {std::uint32_t(h), std::uint32_t(h >> 32)};
}

/// An area point's view of its light, broadcast to K lanes: its Sobol points K at a time.
template <int K>
struct AreaLanes {
    Vec3v<K> position, u, v, origin, normal, view, front;
    const Material* material;
    Vec3 intensity;
    LightSeeds seeds;

    AreaLanes(const Light& light, const AreaPoint& p)
        : position(light.position), u(light.edge_u), v(light.edge_v), origin(p.origin),
          normal(p.normal), view(p.view),
          // Only its sign is used: the direction, which does not overflow for huge lights.
          front(cross_direction(light.edge_u, light.edge_v)), material(p.material),
          intensity(light.intensity), seeds(light_seeds(p)) {}

    /// Points base .. base + K - 1 of the set: the segments to them (`to`), their Lambert and
    /// Phong terms (`seen`, shadows aside), and the lanes below `end` whose point is in front of
    /// the shading point's surface and sees the light's front (the others see nothing).
    vbool<K> terms(std::uint32_t base, std::uint32_t end, Vec3v<K>& to, Vec3v<K>& seen) const {
        static constexpr std::array<float, 16> kLane = {0, 1, 2,  3,  4,  5,  6,  7,
                                                        8, 9, 10, 11, 12, 13, 14, 15};
        const LightPoints<K> q = light_points<K>(base, seeds);
        to = (position + u * q.s + v * q.t) - origin;
        const vfloat<K> zero(0.0f);
        const vbool<K> lit =
            (vfloat<K>::load_unaligned(kLane.data()) < vfloat<K>(float(end - base))) &
            (dot(normal, to) > zero) & (dot(front, to) < zero);
        seen = Vec3v<K>(Vec3{0, 0, 0});
        if (any(lit))
            seen = select(lit, phong<K>(*material, normal, normalize_scaled(to), view, intensity),
                          seen);
        return lit;
    }
};

/// The mean of an area point's unshadowed terms over points [0, count) of its Sobol set, K at
/// a time: what the rays to them would bring if none were blocked, with none traced.
template <int K>
Vec3 unshadowed_mean(const Light& light, const AreaPoint& p, std::uint32_t count) {
    const AreaLanes<K> lanes(light, p);
    Vec3v<K> sum(Vec3{0, 0, 0}), to, seen;
    for (std::uint32_t base = 0; base < count; base += K) {
        lanes.terms(base, count, to, seen);
        sum += seen;
    }
    return Vec3{reduce_add(sum.x), reduce_add(sum.y), reduce_add(sum.z)} / float(count);
}

/// Shadow rays toward Sobol points [first, last) of each listed area point's set (W at a time),
/// and with `corners` toward the light's 4 corners as well. Sobol rays count toward the point's
/// estimate (area_rays_of), those that see nothing too; corner rays only test agreement (their
/// terms are not summed, as the corners are no uniform sample), and a corner behind the point's
/// surface or the light's back marks the point as disagreeing, since its visibility there says
/// nothing.
void push_sobol_rays(const World& world, Scratch& sc, const std::vector<std::uint32_t>& points,
                     std::uint32_t first, std::uint32_t last, bool corners) {
    for (const std::uint32_t a : points) {
        const AreaPoint& p = sc.area_points[a];
        const Light& light = world.lights[p.light];
        const Vec3 front = cross_direction(light.edge_u, light.edge_v);
        for (int c = 0; corners && c < 4 && !sc.area_differs[a]; ++c) {
            const Vec3 to = area_point(light, float(c & 1), float(c >> 1)) - p.origin;
            if (dot(p.normal, to) <= 0.0f || dot(front, to) >= 0.0f) {
                sc.area_differs[a] = 1;
                continue;
            }
            sc.area_rays.push(Ray{p.origin, to, 0.0f, 1.0f - 1e-4f});
            sc.area_of.push_back(a);
            sc.area_seen.push_back(Vec3{0, 0, 0});
        }
        if (first >= last) continue;
        sc.area_rays_of[a] += last - first;
        const AreaLanes<W> lanes(light, p);
        Vec3v<W> to, seen;
        for (std::uint32_t base = first; base < last; base += W) {
            for (std::uint32_t bits = movemask(lanes.terms(base, last, to, seen)); bits != 0;
                 bits &= bits - 1) {
                const int i = std::countr_zero(bits);
                sc.area_rays.push(Ray{p.origin, lane(to, i), 0.0f, 1.0f - 1e-4f});
                sc.area_of.push_back(a);
                sc.area_seen.push_back(lane(seen, i));
            }
        }
    }
}

/// The corners rule (ShadowRule::corners). Seen from the shading point, an occluder's edge
/// across the light is locally a straight line, so the part of the (convex) light it leaves in
/// view is convex and holds the convex hull of every corner in view: where the 4 corners agree,
/// the light is whole or gone, and where an edge starts to cover it or leaves the last of it
/// (the rims of the penumbra, where jittered rays all agree by chance) a corner is the first to
/// tell. The first pass traces the corners and the first N / R^2 points of the point's Sobol set
/// (N = shadow_samples, R = shadow_refine), which catch an occluder smaller than the light that
/// no corner sees. Where every ray brings the same light, all of it or none, the point is taken
/// as fully lit, its N unshadowed terms averaged without rays (unshadowed_mean), or fully dark;
/// elsewhere (the penumbra, transparent occluders whose insides the corners cannot judge, a
/// light partly behind the point's surface) the set goes on to N points, each prefix a
/// stratified net the later points complement. R = 1: N Sobol rays everywhere, no corners.
void shade_area_corners(const World& world, const WaveSettings& settings, bool transparent_scene,
                        Scratch& sc, const std::vector<std::uint32_t>& strong,
                        const std::vector<std::uint32_t>& weak, Vec3* out, WaveCounters& counters) {
    const std::uint32_t total =
        std::uint32_t(std::clamp(settings.shadow_samples, 1, int(kMaxLightPoints)));
    const std::uint32_t refine = std::uint32_t(std::max(1, settings.shadow_refine));
    const bool corners = refine > 1;
    const std::uint32_t first = corners ? total / (refine * refine) : total;
    // The weak points' single rays go in the same stream as the first pass.
    push_area_rays(world, sc, weak, 1, 0);
    push_sobol_rays(world, sc, strong, 0, first, corners);
    trace_area_rays(world, transparent_scene, sc, settings.log, counters);
    std::vector<std::uint32_t> penumbra;
    for (const std::uint32_t a : strong) {
        const Vec3 through = sc.area_first[a];
        const bool dark = max_component(through) <= 0.0f;
        const bool lit = through.x == 1.0f && through.y == 1.0f && through.z == 1.0f;
        if (!corners || sc.area_differs[a] || !(dark || lit)) {
            penumbra.push_back(a);
        } else if (lit) {
            const AreaPoint& p = sc.area_points[a];
            out[p.owner] += p.weight * unshadowed_mean<W>(world.lights[p.light], p, total);
        }
    }
    if (corners && !penumbra.empty()) {
        push_sobol_rays(world, sc, penumbra, first, total, false);
        trace_area_rays(world, transparent_scene, sc, settings.log, counters);
    }
    for (const std::vector<std::uint32_t>* points : {&std::as_const(penumbra), &weak})
        for (const std::uint32_t a : *points) {
            const AreaPoint& p = sc.area_points[a];
            out[p.owner] += p.weight * sc.area_sum[a] / float(sc.area_rays_of[a]);
        }
}

/// Soft shadows of area lights by the seed's adaptive rule (WaveSettings::shadow_samples), or
/// by the corners rule (shade_area_corners): the light's intensity is shared out over the rays a
/// point sends, each visible ray adding its Lambert and Phong terms toward its point of the
/// light. A ray that is behind the shading point's surface or reaches the light's back counts as
/// dark, not as disagreement.
void shade_area_lights(const World& world, const WaveSettings& settings, bool transparent_scene,
                       Scratch& sc, Vec3* out, WaveCounters& counters) {
    const std::size_t count = sc.area_points.size();
    if (count == 0) return;
    const int n = std::max(1, int(std::lround(std::sqrt(double(settings.shadow_samples)))));
    sc.area_sum.assign(count, Vec3{0, 0, 0});
    sc.area_hit.assign(count, 0);
    sc.area_rays_of.assign(count, 0);
    sc.area_first.assign(count, Vec3{-1, -1, -1}); // no ray traced yet
    sc.area_differs.assign(count, 0);
    // Points seen with a full weight get the rule; those far down a path (seen through
    // reflections and refractions at a weight below kWeakPath) one jittered ray over the whole
    // light, as they barely show.
    std::vector<std::uint32_t> strong, weak;
    for (std::size_t a = 0; a < count; ++a)
        (max_component(sc.area_points[a].weight) >= kWeakPath ? strong : weak)
            .push_back(std::uint32_t(a));
    if (settings.shadow_rule == ShadowRule::corners) {
        shade_area_corners(world, settings, transparent_scene, sc, strong, weak, out, counters);
        return;
    }
    push_area_rays(world, sc, strong, n, 0);
    push_area_rays(world, sc, weak, 1, 0);
    std::vector<std::uint32_t> traced(count);
    for (std::size_t a = 0; a < count; ++a) traced[a] = sc.area_rays_of[a];
    trace_area_rays(world, transparent_scene, sc, settings.log, counters);
    // Penumbra: the first rays did not all bring the same light (some reached the light and
    // some did not, or through different transparent surfaces).
    std::vector<std::uint32_t> penumbra;
    for (const std::uint32_t a : strong)
        if ((sc.area_hit[a] > 0 && sc.area_hit[a] < traced[a]) || sc.area_differs[a])
            penumbra.push_back(a);
    if (settings.shadow_refine > 1 && !penumbra.empty()) {
        push_area_rays(world, sc, penumbra, n * settings.shadow_refine, 1);
        trace_area_rays(world, transparent_scene, sc, settings.log, counters);
    }
    for (std::size_t a = 0; a < count; ++a) {
        const AreaPoint& p = sc.area_points[a];
        out[p.owner] += p.weight * sc.area_sum[a] / float(sc.area_rays_of[a]);
    }
}

/// Moves sp's texture coordinates to where the ray from the same origin along `aim` meets the
/// hit's tangent plane, when that is within `reach` of the hit: a camera sample's lookups then
/// filter the region it stands for around the region's centre, not around the sample, and one
/// sample of a flat textured region already reads the region's mean. The coordinates stay in
/// their unit cell of texture space, so that a lookup near a mapping's edge does not wrap round
/// to the opposite edge.
void centre_lookup(const Ray& ray, const Hit& hit, const Vec3& aim, float reach, SurfacePoint& sp) {
    const Vec3 p = ray.at(hit.t);
    const float facing = dot(aim, hit.ng);
    const float along = dot(p - ray.org, hit.ng) / facing;
    if (!(along > 0.0f) || !std::isfinite(along)) return;
    const Vec3 step = ray.org + aim * along - p;
    if (!(dot(step, step) <= reach * reach)) return;
    float ds, dt;
    if (!st_offset(sp.dpds, sp.dpdt, step, ds, dt)) return;
    const auto keep_cell = [](float c, float d) {
        const float lo = std::floor(c), moved = c + d;
        if (!std::isfinite(moved) || !std::isfinite(lo)) return c;
        if (std::floor(moved) == lo) return moved;
        return moved < lo ? lo : std::nextafter(lo + 1.0f, lo);
    };
    sp.s = keep_cell(sp.s, ds), sp.t = keep_cell(sp.t, dt);
}

/// The material and shading normal of every hit of a wave: smooth normals one ray at a time,
/// then the texture maps of all mapped hits together, W lanes per gather.
void surfaces(const World& world, const Wave& wave, float spread, const HitStream& hits,
              const Vec3* aim, Vec3* plain, Scratch& sc) {
    const RayStream& rays = wave.rays;
    const std::size_t n = rays.size();
    sc.material.assign(n, nullptr);
    sc.normal.resize(n);
    sc.cone_width.resize(n);
    sc.mapped.clear(), sc.mapped_of.clear();
    for (std::size_t i = 0; i < n; ++i) {
        if (hits.prim[i] < 0) continue;
        Hit hit;
        hit.t = hits.t[i], hit.u = hits.u[i], hit.v = hits.v[i];
        hit.prim = hits.prim[i], hit.kind = hits.kind[i];
        hit.ng = {hits.ngx[i], hits.ngy[i], hits.ngz[i]};
        const int m = world.material_of(hit);
        const bool mapped = world.mapped(m);
        const Ray ray = rays.ray(i);
        SurfacePoint sp = surface_point(world.surfaces, hit, ray.at(hit.t), mapped);
        sc.normal[i] = sp.ns;
        sc.material[i] = &world.materials[std::size_t(m)];
        const float len = length(ray.dir);
        const float width = wave.cone[i] + spread * hit.t * len;
        sc.cone_width[i] = width;
        if (!mapped) continue;
        // The footprint: the cone's width across, and along the ray's path over the surface
        // widened for the slant (an ellipse with axes width and width / cos).
        const Vec3 d = ray.dir * (1.0f / len);
        const float cosine = dot(d, hit.ng);
        const Vec3 along = d - hit.ng * cosine;
        const float along2 = dot(along, along);
        const Vec3 major =
            along2 > 0.0f
                ? along * (width / (std::sqrt(along2) * std::fmax(std::fabs(cosine), 1e-4f)))
                : Vec3{0, 0, 0};
        if (aim) centre_lookup(ray, hit, aim[wave.owner[i]], length(major) + width, sp);
        sc.mapped.push(std::uint32_t(m), sp, width, major);
        sc.mapped_of.push_back(std::uint32_t(i));
    }
    if (sc.mapped.size() == 0) return;
    apply_maps<W>(world.materials, world.material_maps, sc.mapped);
    for (std::size_t j = 0; j < sc.mapped_of.size(); ++j) {
        sc.material[sc.mapped_of[j]] = &sc.mapped.result[j];
        sc.normal[sc.mapped_of[j]] = sc.mapped.normal[j];
    }
    if (!plain) return;
    for (std::size_t j = 0; j < sc.mapped_of.size(); ++j) {
        const Vec3& read = sc.mapped.result[j].diffuse;
        const Vec3& mean = sc.mapped.plain_diffuse[j];
        Vec3& f = plain[wave.owner[sc.mapped_of[j]]];
        for (int k = 0; k < 3; ++k)
            f[k] = mean[k] == read[k]
                       ? 1.0f // no diffuse map, or one that reads its mean
                       : std::clamp(mean[k] / std::max(read[k], 1e-3f), 0.125f, 8.0f);
    }
}

void shade_waves(const World& world, const RayStream& camera, const WaveSettings& settings,
                 Vec3* out, WaveCounters& counters, const Vec3* aim, Vec3* plain) {
    const int max_depth = settings.max_depth;
    const bool transparent_scene =
        std::any_of(world.materials.begin(), world.materials.end(),
                    [](const Material& m) { return m.transparency > 0.0f; });
    thread_local Scratch scratch;
    const std::size_t n = camera.size(), lights = world.lights.size();
    std::fill(out, out + n, Vec3{0, 0, 0});
    if (plain) std::fill(plain, plain + n, Vec3{1, 1, 1});
    Wave& wave = scratch.current;
    wave.clear();
    for (std::size_t i = 0; i < n; ++i) wave.push(camera.ray(i), std::uint32_t(i), Vec3{1, 1, 1});
    // One shadow stream per light: rays to one point from neighbouring samples make coherent
    // packets, rays to two lights in turn would not (mixed octants).
    scratch.shadow.resize(lights);
    HitStream& hits = scratch.hits;
    std::vector<AreaPoint>& area_points = scratch.area_points;
    for (int depth = 0; depth <= max_depth && wave.rays.size() > 0; ++depth) {
        area_points.clear();
        if (settings.log)
            settings.log->record(depth == 0 ? RayLog::Kind::camera : RayLog::Kind::secondary,
                                 wave.rays);
        world.geometry.intersect(wave.rays, hits);
        surfaces(world, wave, settings.cone_spread, hits, depth == 0 ? aim : nullptr,
                 depth == 0 ? plain : nullptr, scratch);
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
            const Material& m = *scratch.material[i];
            // Both faces of a surface are lit: the normals turned toward the viewer, the
            // geometric one deciding which side that is.
            const bool leaving = dot(hit.ng, ray.dir) > 0.0f; // from inside a solid, outward
            const Vec3 nrm = leaving ? -scratch.normal[i] : scratch.normal[i];
            const Vec3 face = leaving ? -hit.ng : hit.ng;
            const Vec3 origin = offset_hit_point(ray, hit.t, face);
            const Vec3 view = normalize(-ray.dir);
            const float opaque = 1.0f - m.transparency;
            colour += w * m.emissive;
            const Vec3 wl = w * opaque; // the weight of the local terms
            colour += wl * (m.ambient * world.ambient_light);
            for (std::size_t j = 0; j < lights; ++j) {
                const Light& light = world.lights[j];
                if (light.kind == Light::Kind::area) {
                    area_points.push_back(
                        {origin, nrm, view, wl, std::uint32_t(j), wave.owner[i], &m});
                    continue;
                }
                const Ray to_light = shadow_ray(light, origin);
                if (dot(nrm, to_light.dir) <= 0.0f) continue;
                // Scaled first: |to_light|^2 overflows for a light 1e20 away, underflows 1e-20
                // away.
                const Vec3 l = normalize_scaled<1>(to_light.dir);
                const Vec3 arriving = light_arriving(light, l);
                if (max_component(arriving) <= 0.0f) continue;
                const Vec3 seen = phong(m, nrm, l, view, arriving);
                if (opaque > 0.0f) scratch.shadow[j].push(to_light, wave.owner[i], wl * seen);
            }
            if (depth >= max_depth) continue;
            // Secondary rays go on with the cone's width here (flat surfaces keep its spread).
            const float cone = scratch.cone_width[i];
            Vec3 mirror = w * m.mirror_weight();
            if (m.transparency > 0.0f) {
                // Snell: eta = n_from / n_to, the solid's index inside, 1 outside.
                const float eta = leaving ? m.ior : 1.0f / m.ior;
                Vec3 wt = w * m.filter_colour() * m.transparency;
                const Vec3 d = normalize(ray.dir);
                if (settings.schlick) {
                    const float r = leaving ? schlick(-dot(d, nrm), m.ior, 1.0f)
                                            : schlick(-dot(d, nrm), 1.0f, m.ior);
                    mirror += wt * r;
                    wt = wt * (1.0f - r);
                }
                Vec3 t;
                if (!refract(d, nrm, eta, t)) {
                    mirror += wt; // total internal reflection
                } else if (max_component(wt) > settings.cutoff) {
                    next.push(Ray{offset_hit_point(ray, hit.t, -face), t, 0.0f, kInf},
                              wave.owner[i], wt, cone);
                    ++counters.refraction;
                }
            }
            if (max_component(mirror) > settings.cutoff) {
                next.push(Ray{origin, reflect(ray.dir, nrm), 0.0f, kInf}, wave.owner[i], mirror,
                          cone);
                ++counters.reflection;
            }
        }
        for (std::size_t j = 0; j < lights; ++j) {
            Wave& s = scratch.shadow[j];
            transmittance(world, transparent_scene, s.rays, scratch, counters, settings.log);
            for (std::size_t i = 0; i < s.rays.size(); ++i)
                out[s.owner[i]] += s.weight[i] * scratch.transmitted[i];
        }
        shade_area_lights(world, settings, transparent_scene, scratch, out, counters);
        std::swap(scratch.current, scratch.next);
    }
}

} // namespace pips
