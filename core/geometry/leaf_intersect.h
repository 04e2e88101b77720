#pragma once
// The leaf tests: one ray, or K rays, against the primitives of one BVH leaf (one kind per leaf).
// Prims is Geometry::Data (geometry.cpp): per-kind SoA arrays in leaf order.

#include <bit>
#include <cstdint>

#include "core/geometry/csg_packet.h"
#include "core/geometry/hit.h"
#include "core/geometry/hit_finish.h"
#include "core/geometry/shape_data.h"
#include "core/geometry/triangle.h"

namespace pips {

/// Lanes of one ray's leaf test against a leaf's triangles (leaves hold at most 8 by default).
inline constexpr int kLeafLanes = 8;

/// The triangle coordinate arrays in a ray's axis order (TriangleRay's kx, ky, kz): p[3 v + k]
/// is coordinate k of vertex v. A ray's permutation is a choice of arrays, made once per ray (or
/// per coherent packet) rather than a select of components in every test.
struct PermutedVertices {
    const float* p[9];

    template <class Prims>
    PermutedVertices(const Prims& d, int kx, int ky, int kz) {
        const float* const v[9] = {d.x0.data(), d.y0.data(), d.z0.data(), d.x1.data(), d.y1.data(),
                                   d.z1.data(), d.x2.data(), d.y2.data(), d.z2.data()};
        const int axes[3] = {kx, ky, kz};
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) p[3 * j + k] = v[3 * j + axes[k]];
    }
};

/// One ray against the triangles [i, i + n) of a leaf, up to kLeafLanes of them in one test (the
/// coordinate arrays are padded so that the loads stay inside them); tri.tmax bounds the hits.
/// `vertices` are in tri's axis order.
[[gnu::always_inline]] inline TriangleHit<kLeafLanes>
triangle_block(const PermutedVertices& vertices, std::size_t i, int n, const TriangleRay<1>& tri) {
    using F = vfloat<kLeafLanes>;
    const float* const* p = vertices.p;
    const F ox(tri.org[tri.kx]), oy(tri.org[tri.ky]), oz(tri.org[tri.kz]);
    auto vertex = [&](int v) {
        return Vec3v<kLeafLanes>{load_unaligned<kLeafLanes>(p[3 * v] + i) - ox,
                                 load_unaligned<kLeafLanes>(p[3 * v + 1] + i) - oy,
                                 load_unaligned<kLeafLanes>(p[3 * v + 2] + i) - oz};
    };
    return watertight_hit<kLeafLanes>(vertex(0), vertex(1), vertex(2), F(tri.sx), F(tri.sy),
                                      F(tri.sz), F(tri.tmin), F(tri.tmax),
                                      first_lanes<kLeafLanes>(n));
}

/// The closest of a block's hits (some lane hit): its lane, the first of equal distances.
inline int nearest_lane(const TriangleHit<kLeafLanes>& h, float& t) {
    t = reduce_min(select(h.hit, h.t, vfloat<kLeafLanes>(kInf)));
    return std::countr_zero(movemask(h.hit & (h.t == vfloat<kLeafLanes>(t))));
}

/// One ray against the primitives [first, first + count) of `kind`; ray.tmax shrinks to each
/// closer hit. Returns whether anything was hit (for kAny: at the first hit). The hit's prim and
/// kind refer to the kind arrays (leaf order) until finish_hit maps them to input ids.
template <bool kAny, class Prims>
bool leaf_hit1(const Prims& d, std::uint32_t first, int count, PrimKind kind, Ray& ray,
               TriangleRay<1>& tri, const PermutedVertices& vertices, Hit& hit) {
    bool found = false;
    if (kind == PrimKind::triangle) {
        for (int j = 0; j < count; j += kLeafLanes) {
            const std::size_t i = first + std::size_t(j);
            tri.tmax = ray.tmax;
            const TriangleHit<kLeafLanes> h = triangle_block(vertices, i, count - j, tri);
            if (none(h.hit)) continue;
            if constexpr (kAny) return true;
            float t;
            const int l = nearest_lane(h, t);
            ray.tmax = t;
            hit.t = t, hit.u = lane(h.u, l), hit.v = lane(h.v, l);
            hit.prim = std::int32_t(i) + l;
            hit.kind = std::int32_t(PrimKind::triangle);
            found = true;
        }
        return found;
    }
    if (kind == PrimKind::csg) {
        for (int j = 0; j < count; ++j) {
            const csg::Tree& tree = d.csg[first + std::size_t(j)];
            if constexpr (kAny) {
                if (csg::occluded1(tree, ray)) return true;
                continue;
            }
            const csg::CsgHit h = csg::intersect1(tree, ray);
            if (!h.hit) continue;
            ray.tmax = h.at.t;
            // The leaf and its primitive ride in u and v until finish_hit resolves them.
            hit.t = h.at.t, hit.u = int_as_float(h.at.leaf), hit.v = int_as_float(h.at.prim);
            hit.prim = std::int32_t(first) + j;
            hit.kind = std::int32_t(PrimKind::csg);
            hit.ng = h.at.n;
            found = true;
        }
        return found;
    }
    for (int j = 0; j < count; ++j) {
        const std::size_t i = first + std::size_t(j);
        const ShapeData& shape = d.shapes[shape_slot(kind)][i];
        const ShapeSpan<1> s = shape_span<1>(shape, kind, ray);
        float t;
        Vec3 normal;
        if (!first_crossing<1>(s, ray.tmin, ray.tmax, t, normal)) continue;
        if constexpr (kAny) return true;
        ray.tmax = t;
        hit.t = t, hit.u = 0, hit.v = 0;
        hit.prim = std::int32_t(i);
        hit.kind = std::int32_t(kind);
        hit.ng = transform_normal<1>(shape.world_to_object, normal);
        found = true;
    }
    return found;
}

/// What a transmit traversal carries per lane besides the any-hit state: the light let through
/// so far, and the lanes left to the caller (Geometry::transmit).
template <int K>
struct Passing {
    Vec3v<K> through;
    vbool<K> redo;
};

/// Whether a triangle leaf is cheaper tested ray by ray, each live lane against up to
/// kLeafLanes triangles at once, than as a packet, all K lanes against one triangle at a time:
/// a leaf most of whose lanes missed its box (the frustum of a packet is looser than its rays)
/// costs the packet as many tests as it has triangles. kLaneCost is what one ray's block test
/// costs, lane extraction and write-back included, in packet tests: measured, not derived
/// (docs/bvh.md, "Leaves ray by ray").
inline constexpr int kLaneCost = 2;
inline bool leaf_by_lanes(int triangles, int live) {
    return live * ((triangles + kLeafLanes - 1) / kLeafLanes) * kLaneCost < triangles;
}

/// leaf_packet's triangle leaf, ray by ray (leaf_by_lanes): each live lane is the single-ray
/// kernel's leaf test (triangle_block, the same arithmetic and the same hit), written back into
/// its lane. Out of line, so that the packet leaf loop around the call keeps its registers.
template <int K, bool kAny, bool kThrough, class Prims>
[[gnu::noinline]] bool leaf_lanes(const Prims& d, std::uint32_t first, int prims,
                                  const TriangleRay<K>& tri, const vbool<K>& live, vbool<K>& active,
                                  vfloat<K>& tmax, HitK<K>& hit, vbool<K>& occluded,
                                  Passing<K>* pass) {
    using F = vfloat<K>;
    bool shrank = false;
    for (std::uint32_t bits = movemask(live); bits; bits &= bits - 1) {
        const int l = std::countr_zero(bits);
        TriangleRay<1> one = TriangleRay<1>::lane_of(tri, l);
        one.tmax = lane(tmax, l);
        const PermutedVertices vertices(d, one.kx, one.ky, one.kz);
        int best = -1;
        float u = 0, v = 0;
        for (int j = 0; j < prims; j += kLeafLanes) {
            const std::size_t i = first + std::size_t(j);
            const TriangleHit<kLeafLanes> h = triangle_block(vertices, i, prims - j, one);
            if (none(h.hit)) continue;
            if constexpr (kAny) {
                best = int(i) + std::countr_zero(movemask(h.hit)); // the first, as the packet's
                break;
            } else {
                const int k = nearest_lane(h, one.tmax);
                best = int(i) + k, u = lane(h.u, k), v = lane(h.v, k);
            }
        }
        if (best < 0) continue;
        const vbool<K> m = lane_mask<K>(1u << l);
        if constexpr (kAny) {
            if constexpr (kThrough) {
                const Vec3& f = d.triangle_pass[std::size_t(best)];
                if (f.x > 0.0f || f.y > 0.0f || f.z > 0.0f) pass->redo = pass->redo | m;
            }
            occluded = occluded | m;
            active = active & !m;
        } else {
            tmax = select(m, F(one.tmax), tmax);
            hit.t = select(m, F(one.tmax), hit.t);
            hit.u = select(m, F(u), hit.u);
            hit.v = select(m, F(v), hit.v);
            hit.ng = select(m, Vec3v<K>(d.normal[std::size_t(best)]), hit.ng);
            hit.prim = select(m, vint<K>(best), hit.prim);
            hit.kind = select(m, vint<K>(std::int32_t(PrimKind::triangle)), hit.kind);
            shrank = true;
        }
    }
    if constexpr (kAny) return none(active);
    return shrank;
}

/// K rays against the primitives [first, first + prims) of `kind`; `live` are the lanes that
/// may reach them. Closest hit: tmax and hit shrink per lane; returns whether some lane hit. Any
/// hit: occluded lanes join `occluded` and leave `active`; returns true when no active lane is
/// left. Hits keep the unnormalized normal and leaf-order ids until finish_packet. With
/// kThrough (an any-hit traversal for Geometry::transmit), a CSG tree's boundaries multiply the
/// lanes' pass->through and occlude only the lanes it leaves dark, and a transparent surface of
/// another kind ends its lanes as pass->redo. A triangle leaf that few lanes reach goes ray by
/// ray (leaf_lanes).
template <int K, bool kAny, class Prims, bool kThrough = false>
bool leaf_packet(const Prims& d, std::uint32_t first, int prims, PrimKind kind, const RayK<K>& rays,
                 TriangleRay<K>& tri, vbool<K> live, vbool<K>& active, vfloat<K>& tmax,
                 HitK<K>& hit, vbool<K>& occluded, Passing<K>* pass = nullptr) {
    if (kind == PrimKind::triangle && leaf_by_lanes(prims, count(live)))
        return leaf_lanes<K, kAny, kThrough>(d, first, prims, tri, live, active, tmax, hit,
                                             occluded, pass);
    bool shrank = false;
    using F = vfloat<K>;
    // With one permutation for all lanes (coherent packets), the coordinate arrays are picked
    // once for the leaf, in local pointers the compiler keeps in registers.
    const bool uniform = kind == PrimKind::triangle && tri.uniform_kz >= 0;
    const PermutedVertices vertices =
        uniform ? PermutedVertices(d, tri.uniform_kx, tri.uniform_ky, tri.uniform_kz)
                : PermutedVertices(d, 0, 1, 2);
    const float* const* p = vertices.p;
    for (int j = 0; j < prims; ++j) {
        const std::size_t i = first + std::size_t(j);
        vbool<K> got;
        F t;
        if (kind == PrimKind::triangle) {
            tri.tmax = tmax;
            const TriangleHit<K> h =
                uniform ? intersect_triangle_permuted<K>(tri, live, {p[0][i], p[1][i], p[2][i]},
                                                         {p[3][i], p[4][i], p[5][i]},
                                                         {p[6][i], p[7][i], p[8][i]})
                        : intersect_triangle<K>(tri, live, d.v0(i), d.v1(i), d.v2(i));
            got = h.hit;
            if (none(got)) continue; // most tests: nothing to write
            t = h.t;
            if constexpr (!kAny) {
                hit.u = select(got, h.u, hit.u);
                hit.v = select(got, h.v, hit.v);
                hit.ng = select(got, Vec3v<K>(d.normal[i]), hit.ng);
            }
        } else if (kind == PrimKind::csg) {
            RayK<K> r = rays;
            r.tmax = tmax;
            if constexpr (kThrough) {
                const auto passes = [&](std::int32_t leaf, std::int32_t prim) {
                    std::int32_t k, p;
                    resolve_csg(d, std::int32_t(i), leaf, prim, k, p);
                    return d.pass.of(PrimKind(k), p);
                };
                // (1, 1, 1) in the lanes that are not live: no select needed.
                pass->through = pass->through * csg::transmit<K>(d.csg[i], r, live, passes);
                const F zero(0.0f);
                got = live & (pass->through.x <= zero) & (pass->through.y <= zero) &
                      (pass->through.z <= zero);
                if (none(got)) continue;
            } else if constexpr (kAny) {
                got = live & csg::occluded<K>(d.csg[i], r, live);
                if (none(got)) continue;
            } else {
                const csg::CsgHitK<K> h = csg::intersect<K>(d.csg[i], r, live);
                got = live & h.hit;
                if (none(got)) continue;
                t = h.t;
                hit.ng = select(got, h.n, hit.ng);
                hit.u = select(got, int_as_float(h.leaf), hit.u);
                hit.v = select(got, int_as_float(h.prim), hit.v);
            }
        } else {
            RayK<K> r = rays;
            r.tmax = tmax;
            const ShapeData& shape = d.shapes[shape_slot(kind)][i];
            const ShapeSpan<K> s = shape_span<K>(shape, kind, r);
            Vec3v<K> normal;
            got = live & first_crossing<K>(s, rays.tmin, tmax, t, normal);
            if (none(got)) continue;
            if constexpr (!kAny) {
                hit.ng = select(got, transform_normal<K>(shape.world_to_object, normal), hit.ng);
                hit.u = select(got, F(0.0f), hit.u);
                hit.v = select(got, F(0.0f), hit.v);
            }
        }
        if constexpr (kThrough) {
            if (kind != PrimKind::csg) {
                const Vec3& f = kind == PrimKind::triangle ? d.triangle_pass[i]
                                                           : d.shape_pass[shape_slot(kind)][i];
                if (f.x > 0.0f || f.y > 0.0f || f.z > 0.0f) pass->redo = pass->redo | got;
            }
        }
        if constexpr (kAny) {
            occluded = occluded | got;
            active = active & !got;
            live = live & !got;
            if (none(active)) return true;
        } else {
            tmax = select(got, t, tmax);
            shrank = true;
            hit.t = select(got, t, hit.t);
            hit.prim = select(got, vint<K>(std::int32_t(i)), hit.prim);
            hit.kind = select(got, vint<K>(std::int32_t(kind)), hit.kind);
        }
    }
    return shrank;
}

} // namespace pips
