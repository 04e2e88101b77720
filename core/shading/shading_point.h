#pragma once
// The material and shading normal a hit is shaded with: the hit primitive's material with its
// texture maps applied, and its smooth (and bumped) normal.

#include "core/world.h"

namespace pips {

struct ShadingPoint {
    Material material;
    Vec3 normal; ///< unit, on the side of the hit's geometric normal
};

/// One hit at point p, maps applied one lane at a time: the oracle of the batched path
/// (core/render/wavefront.cpp gathers whole waves through apply_maps<W>).
inline ShadingPoint shading_point(const World& world, const Hit& hit, const Vec3& p) {
    const int m = world.material_of(hit);
    const bool mapped = world.mapped(m);
    const SurfacePoint sp = surface_point(world.surfaces, hit, p, mapped);
    if (!mapped) return {world.materials[std::size_t(m)], sp.ns};
    MapBatch batch;
    batch.push(std::uint32_t(m), sp);
    apply_maps<1>(world.materials, world.material_maps, batch);
    return {batch.result[0], batch.normal[0]};
}

} // namespace pips
