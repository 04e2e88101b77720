#pragma once
// Texture maps on materials: the six slots the seed tracer's name flags ask for (diffuse,
// ambient and specular colour, transparency, shininess, bump), each decal or modulate, and how a
// batch of shading points gets its material values from them. Lookups run K lanes at a time as
// gathers over SoA arrays of (s, t); K = 1 is the oracle. Rules: docs/textures.md.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/shading/material.h"
#include "core/shading/surface.h"
#include "core/shading/texture.h"

namespace pips {

/// The material property a map drives (the order of scene::MapSlot).
enum class TextureSlot : std::uint8_t { diffuse, ambient, specular, transparency, shininess, bump };
inline constexpr int kTextureSlots = 6;

struct MaterialMap {
    std::shared_ptr<const Texture> texture; ///< null: no map in this slot
    bool modulate = false; ///< texel times the material's value; else the texel replaces it
    TextureWraps wrap;
    /// Transparency maps only, before modulate: the texel is an opacity scaling the material's,
    /// transparency' = 1 - (1 - transparency) * texel (an OBJ map_d).
    bool opacity = false;
};

/// A material's maps. Shininess is always modulated; the bump map's height h in [0, 1] displaces
/// the surface by bump_scale * h along the normal (world units).
struct MaterialMaps {
    std::array<MaterialMap, kTextureSlots> slots;
    float bump_scale = 0.01f;

    const MaterialMap& operator[](TextureSlot s) const { return slots[std::size_t(s)]; }
    MaterialMap& operator[](TextureSlot s) { return slots[std::size_t(s)]; }
    bool any() const {
        for (const MaterialMap& m : slots)
            if (m.texture) return true;
        return false;
    }
};

/// The normal of a bump-mapped surface: with height gradient (dh/ds, dh/dt) and scale k, the
/// displaced surface P + k h N has tangents dP/ds + k dh/ds N and dP/dt + k dh/dt N (Blinn 1978,
/// dropping the terms in dN); its normal is their cross product turned to N's side. N itself
/// where the tangents are degenerate.
Vec3 bumped_normal(const Vec3& n, const Vec3& dpds, const Vec3& dpdt, float dhds, float dhdt,
                   float scale);

/// The variance per tangent axis of the bumped normal's tilt, for slopes (dh/ds, dh/dt) of
/// covariance (vss, vst, vtt) at a point with normal n and tangents dP/ds, dP/dt under bump
/// scale `scale` (first order in the slopes); 0 where nothing spreads or the tangents are
/// degenerate.
float slope_tilt(const Vec3& n, const Vec3& dpds, const Vec3& dpdt, float vss, float vst, float vtt,
                 float scale);

/// Material m as seen through normals spread with tilt variance `tilt` per axis about the
/// shading normal: the diffuse weight shortened, the specular lobe wider and lower.
void roughen(Material& m, float tilt);

/// The texture-coordinate offset (ds, dt) of a step v on a surface with tangents dP/ds, dP/dt:
/// v = dP/ds ds + dP/dt dt, in the least-squares sense for a v off the tangent plane. False (and
/// zeros) where the tangents are degenerate or the offset is not finite.
bool st_offset(const Vec3& dpds, const Vec3& dpdt, const Vec3& v, float& ds, float& dt);

/// One batch of shading points whose materials have maps, in SoA: the inputs (material index,
/// texture coordinates, derivatives) and the outputs, filled by apply_maps.
struct MapBatch {
    std::vector<std::uint32_t> material;
    std::vector<float> s, t;
    std::vector<Vec3> dpds, dpdt;
    /// Width of the ray's footprint on the surface (world units; 0: none, the finest level)
    /// across its long axis, and the long axis itself (a vector on the surface, its whole
    /// length; zero: a round footprint): they pick the probes and mip level, see probe_plan.
    std::vector<float> footprint;
    std::vector<Vec3> major;
    /// In: the shading normal; out: bumped where the material has a bump map.
    std::vector<Vec3> normal;
    /// Out: the material with every mapped property replaced or modulated.
    std::vector<Material> result;
    /// Out: the diffuse colour with the diffuse map's mean (Texture::mean) in place of its
    /// lookup; the material's own where it has no diffuse map.
    std::vector<Vec3> plain_diffuse;

    std::size_t size() const { return material.size(); }
    void clear();
    void push(std::uint32_t m, const SurfacePoint& sp, float footprint = 0.0f,
              const Vec3& major = {0, 0, 0});
};

/// How one lookup filters a footprint: `count` trilinear probes spaced (step_s, step_t) apart
/// along its long axis, centred on the point, each reading mip `level` blended with the next by
/// `frac`.
struct ProbePlan {
    int count = 1;
    int level = 0;
    float frac = 0.0f;
    float step_s = 0.0f, step_t = 0.0f;
};

/// The most probes one lookup takes: footprints longer than that many times their width are
/// read with wider probes.
inline constexpr int kMaxProbes = 8;

/// Added to the level of detail of colour, transparency and shininess lookups: a bilinear
/// lookup on mip level l averages over a box of 2^l texels convolved with a tent as wide, whose
/// variance (4^l / 4 per axis) is that of a box of width 2^l sqrt(3). So the level for a
/// footprint F texels wide is log2(F / sqrt(3)), which a pixel's box filter measures best
/// (docs/textures.md, "Filtering"). Bump maps keep log2(F): sharper, their dots would sparkle.
inline constexpr float kLodBias = -0.79248125f; // log2(1 / sqrt(3))

/// The probes for a footprint `width` across with long axis `major` (zero: round) on a surface
/// with texture tangents dP/ds, dP/dt, in texture tex: both axes mapped to texels, one probe per
/// width along the long one (at most kMaxProbes), and the level of detail log2 of a probe's
/// width in texels (plus kLodBias but for bump maps). One level-0 probe where the footprint or
/// the tangents are degenerate.
ProbePlan probe_plan(const Texture& tex, const Vec3& dpds, const Vec3& dpdt, float width,
                     const Vec3& major);

/// Fills batch.result (and bumps batch.normal) from `materials` and their `maps`, K lanes at a
/// time: for each slot and each run of K points, one gather per texture, probe and mip level
/// the run's lanes use. Each point's probes come from probe_plan; each probe blends the two mip
/// levels around its level of detail (trilinear), and a footprint of 0 (or of a level of detail
/// under 0) reads level 0 alone, bilinearly. Bump maps also yield the spread of their slopes,
/// which roughens the material (slope_tilt, roughen).
/// maps[i] belongs to materials[i]; every batch material index must be < maps.size().
template <int K>
void apply_maps(const std::vector<Material>& materials, const std::vector<MaterialMaps>& maps,
                MapBatch& batch);

} // namespace pips
