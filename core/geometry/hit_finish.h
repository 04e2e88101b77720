#pragma once
// The last step of a trace: the leaf tests leave leaf-order ids and unnormalized normals in the
// hit; these map them to input ids and unit normals. Prims is Geometry::Data (geometry.cpp).

#include <bit>
#include <cstdint>

#include "core/geometry/csg.h"
#include "core/geometry/hit.h"
#include "core/geometry/shape_data.h"
#include "simd/simd.h"

namespace pips {

/// Hits of K rays that found nothing: t = tmax, prim -1.
template <int K>
HitK<K> miss_hits(const vfloat<K>& tmax) {
    HitK<K> h;
    h.t = tmax, h.u = vfloat<K>(0.0f), h.v = vfloat<K>(0.0f);
    h.prim = vint<K>(-1), h.kind = vint<K>(0);
    h.ng = {vfloat<K>(0.0f), vfloat<K>(0.0f), vfloat<K>(0.0f)};
    return h;
}

/// The (kind, prim) a hit on leaf `leaf`, primitive `prim` of CSG tree `tree` reports.
template <class Prims>
void resolve_csg(const Prims& d, std::int32_t tree, std::int32_t leaf, std::int32_t prim,
                 std::int32_t& kind_out, std::int32_t& prim_out) {
    const csg::Leaf& l = d.csg[std::size_t(tree)].leaves()[std::size_t(leaf)];
    const bool triangles = l.kind == csg::LeafKind::mesh || l.kind == csg::LeafKind::surface;
    kind_out = std::int32_t(l.source_kind);
    prim_out = l.source_prim + (triangles ? prim : 0);
}

/// Maps one ray's hit from its leaf-order index to its input index and completes its unit normal.
template <class Prims>
void finish_hit(const Prims& d, Hit& h) {
    if (h.prim < 0) return;
    const auto i = std::size_t(h.prim);
    if (PrimKind(h.kind) == PrimKind::csg) {
        resolve_csg(d, h.prim, float_as_int(h.u), float_as_int(h.v), h.kind, h.prim);
        h.u = h.v = 0.0f;
    } else if (PrimKind(h.kind) == PrimKind::triangle) {
        h.ng = d.normal[i];
        h.prim = d.triangle_id[i];
    } else {
        h.prim = d.shape_id[shape_slot(PrimKind(h.kind))][i];
    }
    h.ng = normalize_scaled(h.ng);
}

/// finish_hit for the `found` lanes of a packet: they normalize their normals together and
/// gather their input ids (shape lanes, rare, one by one); the other lanes get prim -1.
template <int K, class Prims>
[[gnu::always_inline]] inline void finish_packet(const Prims& d, HitK<K>& hit,
                                                 const vbool<K>& found) {
    using I = vint<K>;
    hit.ng = select(found, normalize_scaled(hit.ng), hit.ng);
    const vbool<K> tri = found & float_mask(hit.kind == I(std::int32_t(PrimKind::triangle)));
    if (any(tri))
        hit.prim =
            select(tri, gather(d.triangle_id.data(), select(tri, hit.prim, I(0)), tri), hit.prim);
    const std::uint32_t shape_bits = movemask(found) & ~movemask(tri);
    if (shape_bits) {
        alignas(64) std::int32_t prim[K], kind[K];
        alignas(64) float u[K], v[K];
        store(prim, hit.prim), store(kind, hit.kind), store(u, hit.u), store(v, hit.v);
        for (std::uint32_t bits = shape_bits; bits; bits &= bits - 1) {
            const int l = std::countr_zero(bits);
            if (PrimKind(kind[l]) == PrimKind::csg) {
                resolve_csg(d, prim[l], float_as_int(u[l]), float_as_int(v[l]), kind[l], prim[l]);
                u[l] = v[l] = 0.0f;
            } else {
                prim[l] = d.shape_id[shape_slot(PrimKind(kind[l]))][std::size_t(prim[l])];
            }
        }
        hit.prim = load<K>(prim), hit.kind = load<K>(kind);
        hit.u = load<K>(u), hit.v = load<K>(v);
    }
    hit.prim = select(found, hit.prim, I(-1));
}

} // namespace pips
