#include "core/shading/material_maps.h"

#include <bit>
#include <cmath>

namespace pips {

Vec3 bumped_normal(const Vec3& n, const Vec3& dpds, const Vec3& dpdt, float dhds, float dhdt,
                   float scale) {
    const Vec3 ts = dpds + n * (scale * dhds);
    const Vec3 tt = dpdt + n * (scale * dhdt);
    const Vec3 c = cross(ts, tt);
    const float len2 = dot(c, c);
    if (!(len2 > 0.0f) || !std::isfinite(len2)) return n;
    const Vec3 u = c * (1.0f / std::sqrt(len2));
    return dot(u, n) < 0.0f ? -u : u;
}

float slope_tilt(const Vec3& n, const Vec3& dpds, const Vec3& dpdt, float vss, float vst, float vtt,
                 float scale) {
    if (!(vss + vtt > 0.0f)) return 0.0f;
    // The bumped normal's tilt from n is (scale / |dP/ds x dP/dt|) (h_s n x dP/dt + h_t dP/ds x n)
    // to first order; its variance per tangent axis is half the trace of that covariance.
    const Vec3 a = cross(n, dpdt), b = cross(dpds, n), normal = cross(dpds, dpdt);
    const float area2 = dot(normal, normal);
    if (!(area2 > 0.0f) || !std::isfinite(area2)) return 0.0f;
    const float trace = vss * dot(a, a) + 2.0f * vst * dot(a, b) + vtt * dot(b, b);
    const float v = 0.5f * scale * scale * trace / area2;
    return std::isfinite(v) && v > 0.0f ? v : 0.0f;
}

void roughen(Material& m, float tilt) {
    // Normals spread with variance `tilt` per axis around the mean normal: the mean of their
    // n.l is the mean normal's, shortened by 1 - tilt; a Blinn-Phong lobe (n.h)^e ~ exp(-e
    // theta^2 / 2) averaged over them is 1 / (1 + e tilt) times the lobe of exponent
    // e / (1 + e tilt) (Toksvig, "Mipmapping normal maps", 2005, in its Gaussian form).
    const float e = std::max(1.0f, 128.0f * m.shininess);
    const float widen = 1.0f / (1.0f + e * tilt);
    m.diffuse = m.diffuse * (1.0f / (1.0f + tilt));
    m.specular = m.specular * widen;
    m.shininess = e * widen / 128.0f;
}

void MapBatch::clear() {
    material.clear(), s.clear(), t.clear(), dpds.clear(), dpdt.clear(), normal.clear();
    footprint.clear(), major.clear(), result.clear(), plain_diffuse.clear();
}

void MapBatch::push(std::uint32_t m, const SurfacePoint& sp, float width, const Vec3& long_axis) {
    material.push_back(m), s.push_back(sp.s), t.push_back(sp.t);
    dpds.push_back(sp.dpds), dpdt.push_back(sp.dpdt), normal.push_back(sp.ns);
    footprint.push_back(width), major.push_back(long_axis);
}

bool st_offset(const Vec3& dpds, const Vec3& dpdt, const Vec3& v, float& ds, float& dt) {
    const float e = dot(dpds, dpds), f = dot(dpds, dpdt), g = dot(dpdt, dpdt);
    const float det = e * g - f * f;
    ds = dt = 0.0f;
    if (!(det > 0.0f) || !std::isfinite(det)) return false;
    const float vs = dot(v, dpds), vt = dot(v, dpdt);
    const float a = (g * vs - f * vt) / det, b = (e * vt - f * vs) / det;
    if (!std::isfinite(a) || !std::isfinite(b)) return false;
    ds = a, dt = b;
    return true;
}

ProbePlan probe_plan(const Texture& tex, const Vec3& dpds, const Vec3& dpdt, float width,
                     const Vec3& major) {
    ProbePlan plan;
    const Vec3 n = cross(dpds, dpdt);
    const float e = dot(dpds, dpds);
    if (!(width > 0.0f) || !(e > 0.0f)) return plan;
    // The footprint's two axes on the surface: the long one (round footprints: along dP/ds) and
    // the short one across it, both as (s, t) offsets: v = dP/ds ds + dP/dt dt, least squares.
    const Vec3 a = dot(major, major) > 0.0f ? major : dpds * (width / std::sqrt(e));
    const Vec3 across = cross(n, a);
    const float across2 = dot(across, across);
    if (!(across2 > 0.0f)) return plan;
    const Vec3 b = across * (width / std::sqrt(across2));
    float as, at, bs, bt;
    if (!st_offset(dpds, dpdt, a, as, at) || !st_offset(dpds, dpdt, b, bs, bt)) return plan;
    const float w = float(tex.width()), h = float(tex.height());
    float la = std::hypot(as * w, at * h), lb = std::hypot(bs * w, bt * h);
    if (!std::isfinite(la) || !std::isfinite(lb)) return plan;
    if (lb > la) std::swap(la, lb), std::swap(as, bs), std::swap(at, bt);
    // Probes along the long axis, each a trilinear lookup as wide as the short one (at most
    // kMaxProbes: beyond that they widen along the long axis).
    const float ratio = lb > 0.0f ? la / lb : float(kMaxProbes);
    plan.count = ratio > 1.0f ? int(std::min(std::ceil(ratio - 0.05f), float(kMaxProbes))) : 1;
    if (plan.count > 1) plan.step_s = as / float(plan.count), plan.step_t = at / float(plan.count);
    const float texels = std::max(lb, la / float(plan.count));
    const float bias = tex.kind() == TextureKind::bump ? 0.0f : kLodBias;
    const float lod = texels > 0.0f ? std::log2(texels) + bias : 0.0f;
    const int top = tex.levels() - 1;
    if (!(lod > 0.0f)) return plan;
    if (!(lod < float(top))) {
        plan.level = top;
    } else {
        plan.level = int(lod);
        plan.frac = lod - float(plan.level);
    }
    return plan;
}

namespace {

float mix(bool modulate, float base, float texel) {
    return modulate ? base * texel : texel;
}
Vec3 mix(bool modulate, const Vec3& base, const Vec3& texel) {
    return modulate ? base * texel : texel;
}

/// What filter reads for each lane: r, g, b the colour, or the scalar in r, or for bump maps the
/// mean slope (d/ds, d/dt) in r, g and its covariance in ss, st, tt.
template <int K>
struct Filtered {
    alignas(64) float r[K] = {}, g[K] = {}, b[K] = {};
    alignas(64) float ss[K] = {}, st[K] = {}, tt[K] = {};
};

/// One filtered lookup (probe_plan's probes, each trilinear) per lane of `same`, the lanes of
/// the K points from `base` that read tex with `wrap` for slot ts; s, t are their coordinates.
template <int K>
void filter(const Texture& tex, TextureSlot ts, TextureWraps wrap, const MapBatch& batch,
            std::size_t base, std::uint32_t same, vfloat<K> s, vfloat<K> t, Filtered<K>& out) {
    // Bump maps of TextureKind::bump also read the spread of their slopes.
    const bool spread = ts == TextureSlot::bump && tex.slope_spread(1);
    // Each lane's probes: how many, where, their mip level and the next one's weight.
    ProbePlan plan[K];
    int probes = 1;
    for (std::uint32_t p = same; p; p &= p - 1) {
        const int l = std::countr_zero(p);
        const std::size_t i = base + std::size_t(l);
        plan[l] = probe_plan(tex, batch.dpds[i], batch.dpdt[i], batch.footprint[i], batch.major[i]);
        probes = std::max(probes, plan[l].count);
    }
    // One lookup per kind of slot, into r, g, b (bump: value, d/ds, d/dt).
    const auto lookup = [&](const Texture& at, vfloat<K> ps, vfloat<K> pt, vbool<K> lanes, float* x,
                            float* y, float* z) {
        if (ts == TextureSlot::bump) {
            const TextureGradient<K> gr = sample_gradient<K>(at, ps, pt, wrap, lanes);
            store_unaligned(x, gr.ds), store_unaligned(y, gr.dt);
        } else if (ts <= TextureSlot::specular) {
            const TextureRgb<K> c = sample_rgb<K>(at, ps, pt, wrap, lanes);
            store_unaligned(x, c.r), store_unaligned(y, c.g), store_unaligned(z, c.b);
        } else {
            store_unaligned(x, sample_scalar<K>(at, ps, pt, wrap, lanes));
        }
    };
    for (int k = 0; k < probes; ++k) {
        // Probe k of each lane that has one: its (s, t) and its trilinear value.
        std::uint32_t probing = 0;
        alignas(64) float ps[K] = {}, pt[K] = {};
        for (std::uint32_t p = same; p; p &= p - 1) {
            const int l = std::countr_zero(p);
            if (k >= plan[l].count) continue;
            probing |= 1u << l;
            const float at = float(k) - 0.5f * float(plan[l].count - 1);
            ps[l] = batch.s[base + std::size_t(l)] + at * plan[l].step_s;
            pt[l] = batch.t[base + std::size_t(l)] + at * plan[l].step_t;
        }
        const vfloat<K> vs = probes == 1 ? s : load_unaligned<K>(ps);
        const vfloat<K> vt = probes == 1 ? t : load_unaligned<K>(pt);
        for (std::uint32_t unleveled = probing; unleveled;) {
            const int lv = plan[std::countr_zero(unleveled)].level;
            std::uint32_t at_level = 0, blend = 0;
            for (std::uint32_t p = unleveled; p; p &= p - 1) {
                const int l = std::countr_zero(p);
                if (plan[l].level != lv) continue;
                at_level |= 1u << l;
                if (plan[l].frac > 0.0f) blend |= 1u << l;
            }
            unleveled &= ~at_level;
            alignas(64) float r0[K] = {}, g0[K] = {}, b0[K] = {};
            lookup(tex.level(lv), vs, vt, lane_mask<K>(at_level), r0, g0, b0);
            alignas(64) float r1[K] = {}, g1[K] = {}, b1[K] = {};
            if (blend) lookup(tex.level(lv + 1), vs, vt, lane_mask<K>(blend), r1, g1, b1);
            // Bump maps: the slopes' spread inside the texels read (none at level 0), as ss, st,
            // tt into x, y, z.
            alignas(64) float x0[K] = {}, y0[K] = {}, z0[K] = {};
            alignas(64) float x1[K] = {}, y1[K] = {}, z1[K] = {};
            if (spread && lv >= 1) {
                const TextureRgb<K> v =
                    sample_rgb<K>(*tex.slope_spread(lv), vs, vt, wrap, lane_mask<K>(at_level));
                store_unaligned(x0, v.r), store_unaligned(y0, v.g), store_unaligned(z0, v.b);
            }
            if (spread && blend) {
                const TextureRgb<K> v =
                    sample_rgb<K>(*tex.slope_spread(lv + 1), vs, vt, wrap, lane_mask<K>(blend));
                store_unaligned(x1, v.r), store_unaligned(y1, v.g), store_unaligned(z1, v.b);
            }
            for (std::uint32_t p = at_level; p; p &= p - 1) {
                const int l = std::countr_zero(p);
                const float f = plan[l].frac;
                const float vr = f > 0.0f ? r0[l] + f * (r1[l] - r0[l]) : r0[l];
                const float vg = f > 0.0f ? g0[l] + f * (g1[l] - g0[l]) : g0[l];
                const float vb = f > 0.0f ? b0[l] + f * (b1[l] - b0[l]) : b0[l];
                out.r[l] = k == 0 ? vr : out.r[l] + vr;
                out.g[l] = k == 0 ? vg : out.g[l] + vg;
                out.b[l] = k == 0 ? vb : out.b[l] + vb;
                if (!spread) continue;
                // Second moments: the spread inside each probe plus its mean slope's square, so
                // that the probes' differences from each other count too.
                const float vx = x0[l] + f * (x1[l] - x0[l]) + vr * vr;
                const float vy = y0[l] + f * (y1[l] - y0[l]) + vr * vg;
                const float vz = z0[l] + f * (z1[l] - z0[l]) + vg * vg;
                out.ss[l] = k == 0 ? vx : out.ss[l] + vx;
                out.st[l] = k == 0 ? vy : out.st[l] + vy;
                out.tt[l] = k == 0 ? vz : out.tt[l] + vz;
            }
        }
    }
    for (std::uint32_t p = same; p; p &= p - 1) {
        const int l = std::countr_zero(p);
        if (plan[l].count > 1) {
            const float share = 1.0f / float(plan[l].count);
            out.r[l] *= share, out.g[l] *= share, out.b[l] *= share;
            out.ss[l] *= share, out.st[l] *= share, out.tt[l] *= share;
        }
        if (!spread) continue; // ss, st, tt stay 0
        out.ss[l] = std::max(0.0f, out.ss[l] - out.r[l] * out.r[l]);
        out.st[l] = out.st[l] - out.r[l] * out.g[l];
        out.tt[l] = std::max(0.0f, out.tt[l] - out.g[l] * out.g[l]);
    }
}

} // namespace

template <int K>
void apply_maps(const std::vector<Material>& materials, const std::vector<MaterialMaps>& maps,
                MapBatch& batch) {
    const std::size_t n = batch.size();
    batch.result.resize(n);
    batch.plain_diffuse.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        batch.result[i] = materials[batch.material[i]];
        batch.plain_diffuse[i] = batch.result[i].diffuse;
    }
    const std::size_t padded = (n + K - 1) / K * K;
    batch.s.resize(padded, 0.0f), batch.t.resize(padded, 0.0f);
    for (int slot = 0; slot < kTextureSlots; ++slot) {
        const TextureSlot ts = TextureSlot(slot);
        for (std::size_t base = 0; base < n; base += K) {
            const int lanes = int(std::min<std::size_t>(K, n - base));
            const auto map_of = [&](int l) -> const MaterialMap& {
                return maps[batch.material[base + std::size_t(l)]][ts];
            };
            std::uint32_t pending = 0;
            for (int l = 0; l < lanes; ++l)
                if (map_of(l).texture) pending |= 1u << l;
            if (!pending) continue;
            const vfloat<K> s = load_unaligned<K>(&batch.s[base]);
            const vfloat<K> t = load_unaligned<K>(&batch.t[base]);
            while (pending) {
                // The lanes that read the same texture the same way: one gather for them all.
                const MaterialMap& lead = map_of(std::countr_zero(pending));
                std::uint32_t same = 0;
                for (std::uint32_t p = pending; p; p &= p - 1) {
                    const int l = std::countr_zero(p);
                    const MaterialMap& m = map_of(l);
                    if (m.texture == lead.texture && m.wrap.s == lead.wrap.s &&
                        m.wrap.t == lead.wrap.t)
                        same |= 1u << l;
                }
                pending &= ~same;
                Filtered<K> f;
                filter<K>(*lead.texture, ts, lead.wrap, batch, base, same, s, t, f);
                const float *r = f.r, *g = f.g, *b = f.b;
                for (std::uint32_t p = same; p; p &= p - 1) {
                    const int l = std::countr_zero(p);
                    const std::size_t i = base + std::size_t(l);
                    const MaterialMap& m = map_of(l);
                    Material& out = batch.result[i];
                    switch (ts) {
                    case TextureSlot::diffuse: {
                        const Texture& tex = *lead.texture;
                        batch.plain_diffuse[i] = mix(m.modulate, out.diffuse,
                                                     Vec3{tex.mean(0), tex.mean(1), tex.mean(2)});
                        out.diffuse = mix(m.modulate, out.diffuse, Vec3{r[l], g[l], b[l]});
                        break;
                    }
                    case TextureSlot::ambient:
                        out.ambient = mix(m.modulate, out.ambient, Vec3{r[l], g[l], b[l]});
                        break;
                    case TextureSlot::specular:
                        // The mirror weight follows (Material::mirror_weight) unless reflN set it.
                        out.specular = mix(m.modulate, out.specular, Vec3{r[l], g[l], b[l]});
                        break;
                    case TextureSlot::transparency:
                        out.transparency = m.opacity ? 1.0f - (1.0f - out.transparency) * r[l]
                                                     : mix(m.modulate, out.transparency, r[l]);
                        break;
                    case TextureSlot::shininess:
                        out.shininess *= r[l];
                        break;
                    case TextureSlot::bump: {
                        const float scale = maps[batch.material[i]].bump_scale;
                        const float tilt = slope_tilt(batch.normal[i], batch.dpds[i], batch.dpdt[i],
                                                      f.ss[l], f.st[l], f.tt[l], scale);
                        batch.normal[i] = bumped_normal(batch.normal[i], batch.dpds[i],
                                                        batch.dpdt[i], r[l], g[l], scale);
                        if (tilt > 0.0f) {
                            roughen(out, tilt);
                            batch.plain_diffuse[i] =
                                batch.plain_diffuse[i] * (1.0f / (1.0f + tilt));
                        }
                        break;
                    }
                    }
                }
            }
        }
    }
}

template void apply_maps<1>(const std::vector<Material>&, const std::vector<MaterialMaps>&,
                            MapBatch&);
template void apply_maps<W>(const std::vector<Material>&, const std::vector<MaterialMaps>&,
                            MapBatch&);

} // namespace pips
