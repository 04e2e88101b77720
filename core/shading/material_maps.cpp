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

void MapBatch::clear() {
    material.clear(), s.clear(), t.clear(), dpds.clear(), dpdt.clear(), normal.clear();
    footprint.clear(), result.clear();
}

void MapBatch::push(std::uint32_t m, const SurfacePoint& sp, float width) {
    material.push_back(m), s.push_back(sp.s), t.push_back(sp.t);
    dpds.push_back(sp.dpds), dpdt.push_back(sp.dpdt), normal.push_back(sp.ns);
    footprint.push_back(width);
}

namespace {

float mix(bool modulate, float base, float texel) {
    return modulate ? base * texel : texel;
}
Vec3 mix(bool modulate, const Vec3& base, const Vec3& texel) {
    return modulate ? base * texel : texel;
}

} // namespace

template <int K>
void apply_maps(const std::vector<Material>& materials, const std::vector<MaterialMaps>& maps,
                MapBatch& batch) {
    const std::size_t n = batch.size();
    batch.result.resize(n);
    for (std::size_t i = 0; i < n; ++i) batch.result[i] = materials[batch.material[i]];
    const std::size_t padded = (n + K - 1) / K * K;
    batch.s.resize(padded, 0.0f), batch.t.resize(padded, 0.0f);
    alignas(64) float r[K] = {}, g[K] = {}, b[K] = {};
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
                const Texture& tex = *lead.texture;
                // Each lane's mip level and the weight of the next one up.
                alignas(64) float frac[K] = {};
                int level[K] = {};
                const int top = tex.levels() - 1;
                for (std::uint32_t p = same; p; p &= p - 1) {
                    const int l = std::countr_zero(p);
                    const std::size_t i = base + std::size_t(l);
                    const float area = length(cross(batch.dpds[i], batch.dpdt[i]));
                    const float texels =
                        area > 0.0f ? batch.footprint[i] *
                                          std::sqrt(float(tex.width()) * float(tex.height()) / area)
                                    : 0.0f;
                    const float lod = texels > 1.0f ? std::log2(texels) : 0.0f;
                    if (!(lod < float(top))) {
                        level[l] = top;
                    } else {
                        level[l] = int(lod);
                        frac[l] = lod - float(level[l]);
                    }
                }
                // One lookup per kind of slot, into r, g, b (bump: value, d/ds, d/dt).
                const auto lookup = [&](const Texture& at, vbool<K> lanes, float* x, float* y,
                                        float* z) {
                    if (ts == TextureSlot::bump) {
                        const TextureGradient<K> gr =
                            sample_gradient<K>(at, s, t, lead.wrap, lanes);
                        store_unaligned(x, gr.ds), store_unaligned(y, gr.dt);
                    } else if (ts <= TextureSlot::specular) {
                        const TextureRgb<K> c = sample_rgb<K>(at, s, t, lead.wrap, lanes);
                        store_unaligned(x, c.r), store_unaligned(y, c.g), store_unaligned(z, c.b);
                    } else {
                        store_unaligned(x, sample_scalar<K>(at, s, t, lead.wrap, lanes));
                    }
                };
                for (std::uint32_t unleveled = same; unleveled;) {
                    const int lv = level[std::countr_zero(unleveled)];
                    std::uint32_t at_level = 0, blend = 0;
                    for (std::uint32_t p = unleveled; p; p &= p - 1) {
                        const int l = std::countr_zero(p);
                        if (level[l] != lv) continue;
                        at_level |= 1u << l;
                        if (frac[l] > 0.0f) blend |= 1u << l;
                    }
                    unleveled &= ~at_level;
                    alignas(64) float r0[K] = {}, g0[K] = {}, b0[K] = {};
                    lookup(tex.level(lv), lane_mask<K>(at_level), r0, g0, b0);
                    alignas(64) float r1[K] = {}, g1[K] = {}, b1[K] = {};
                    if (blend) lookup(tex.level(lv + 1), lane_mask<K>(blend), r1, g1, b1);
                    for (std::uint32_t p = at_level; p; p &= p - 1) {
                        const int l = std::countr_zero(p);
                        const float f = frac[l];
                        r[l] = f > 0.0f ? r0[l] + f * (r1[l] - r0[l]) : r0[l];
                        g[l] = f > 0.0f ? g0[l] + f * (g1[l] - g0[l]) : g0[l];
                        b[l] = f > 0.0f ? b0[l] + f * (b1[l] - b0[l]) : b0[l];
                    }
                }
                for (std::uint32_t p = same; p; p &= p - 1) {
                    const int l = std::countr_zero(p);
                    const std::size_t i = base + std::size_t(l);
                    const MaterialMap& m = map_of(l);
                    Material& out = batch.result[i];
                    switch (ts) {
                    case TextureSlot::diffuse:
                        out.diffuse = mix(m.modulate, out.diffuse, Vec3{r[l], g[l], b[l]});
                        break;
                    case TextureSlot::ambient:
                        out.ambient = mix(m.modulate, out.ambient, Vec3{r[l], g[l], b[l]});
                        break;
                    case TextureSlot::specular:
                        // The mirror weight follows (Material::mirror_weight) unless reflN set it.
                        out.specular = mix(m.modulate, out.specular, Vec3{r[l], g[l], b[l]});
                        break;
                    case TextureSlot::transparency:
                        out.transparency = mix(m.modulate, out.transparency, r[l]);
                        break;
                    case TextureSlot::shininess:
                        out.shininess *= r[l];
                        break;
                    case TextureSlot::bump:
                        batch.normal[i] =
                            bumped_normal(batch.normal[i], batch.dpds[i], batch.dpdt[i], r[l], g[l],
                                          maps[batch.material[i]].bump_scale);
                        break;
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
