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

/// One batch of shading points whose materials have maps, in SoA: the inputs (material index,
/// texture coordinates, derivatives) and the outputs, filled by apply_maps.
struct MapBatch {
    std::vector<std::uint32_t> material;
    std::vector<float> s, t;
    std::vector<Vec3> dpds, dpdt;
    /// Width of the ray's footprint on the surface (world units; 0: none, the finest level):
    /// picks the mip level, see apply_maps.
    std::vector<float> footprint;
    /// In: the shading normal; out: bumped where the material has a bump map.
    std::vector<Vec3> normal;
    /// Out: the material with every mapped property replaced or modulated.
    std::vector<Material> result;

    std::size_t size() const { return material.size(); }
    void clear();
    void push(std::uint32_t m, const SurfacePoint& sp, float footprint = 0.0f);
};

/// Fills batch.result (and bumps batch.normal) from `materials` and their `maps`, K lanes at a
/// time: for each slot and each run of K points, one gather per texture (and mip level) the
/// run's lanes use. A point's level of detail is log2 of its footprint in texels,
/// footprint * sqrt(width * height / |dP/ds x dP/dt|); lookups blend the two mip levels around
/// it (trilinear), and a footprint of 0 (or under a texel) reads level 0 alone, bilinearly.
/// maps[i] belongs to materials[i]; every batch material index must be < maps.size().
template <int K>
void apply_maps(const std::vector<Material>& materials, const std::vector<MaterialMaps>& maps,
                MapBatch& batch);

} // namespace pips
