#include "core/geometry/geometry.h"

#include <bit>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/bvh/build.h"
#include "core/bvh/wide.h"
#include "core/geometry/box.h"
#include "core/geometry/csg_packet.h"
#include "core/geometry/cylinder.h"
#include "core/geometry/sphere.h"
#include "core/geometry/triangle.h"

/// Traversal counters: the kernels below take kCount, true when the caller passed a stats
/// pointer, so release kernels without one compile the counting away.
#define PIPS_COUNT(field, n)                                                                       \
    do {                                                                                           \
        if constexpr (kCount) stats->field += (n);                                                 \
    } while (0)

namespace pips {

namespace {

/// Lanes of one ray's leaf test against a leaf's triangles (leaves hold at most 8 by default).
constexpr int kLeafLanes = 8;
/// pbrt-v4's conservative slab factor 1 + 2 gamma(3): the box test rounds (lo - org) * rdir
/// twice, and tfar is widened by that bound so a ray never misses a box it touches.
constexpr float kSlabRobust = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);
/// Directions smaller than this are replaced by it (keeping the sign) before 1 / d, so that
/// (lo - org) * rdir is never 0 * inf (a slab distance may overflow to inf, with the sign that
/// keeps the box test right). The smallest normal float, not 1e-30: shadow rays in a scene
/// 1e-30 across have components of 1e-31, which a larger floor bent enough to miss boxes.
constexpr float kMinDirection = 0x1p-126f;

struct ShapeData {
    Affine world_to_object;
    float radius = 0, height = 0;
    Vec3 half_size{0, 0, 0};
};

} // namespace

struct Geometry::Data {
    bvh::Config config;
    std::vector<bvh::WideNode> wide; ///< the tree collapsed 8-wide: every kernel traverses it
    AlignedVector<float> x0, y0, z0, x1, y1, z1, x2, y2, z2; // triangles in leaf order, padded
    /// Each triangle's unnormalized geometric normal (v1 - v0) x (v2 - v0), in leaf order: a hit
    /// takes three numbers instead of computing it from nine.
    std::vector<Vec3> normal;
    std::vector<std::int32_t> triangle_id;
    std::vector<ShapeData> shapes[3]; // sphere, cylinder, box, in leaf order
    std::vector<std::int32_t> shape_id[3];
    std::vector<csg::Tree> csg; // CSG trees in leaf order
    AABB bounds;
    std::size_t triangles = 0, shape_total = 0;

    Vec3 v0(std::size_t i) const { return {x0[i], y0[i], z0[i]}; }
    Vec3 v1(std::size_t i) const { return {x1[i], y1[i], z1[i]}; }
    Vec3 v2(std::size_t i) const { return {x2[i], y2[i], z2[i]}; }
};

namespace {

using Data = Geometry::Data;

/// A primitive kind as the BVH keeps it: a small tag that leaves do not mix.
std::uint32_t kind_tag(PrimKind kind) {
    return std::uint32_t(kind);
}

int shape_slot(PrimKind k) {
    return int(k) - 1;
}

float safe_direction(float d) {
    return std::fabs(d) < kMinDirection ? std::copysign(kMinDirection, d) : d;
}

template <int K>
Vec3v<K> safe_rcp(const Vec3v<K>& d) {
    Vec3v<K> r;
    for (int k = 0; k < 3; ++k) {
        const vbool<K> small = abs(d[k]) < vfloat<K>(kMinDirection);
        const vfloat<K> safe = select(small, copysign(vfloat<K>(kMinDirection), d[k]), d[k]);
        r[k] = vfloat<K>(1.0f) / safe;
    }
    return r;
}

template <int K>
[[gnu::always_inline]] inline vbool<K> box_hit(const float lo[3], const float hi[3],
                                               const Vec3v<K>& org, const Vec3v<K>& rdir,
                                               const vfloat<K>& tmin, const vfloat<K>& tmax) {
    using F = vfloat<K>;
    const F t0x = (F(lo[0]) - org.x) * rdir.x, t1x = (F(hi[0]) - org.x) * rdir.x;
    const F t0y = (F(lo[1]) - org.y) * rdir.y, t1y = (F(hi[1]) - org.y) * rdir.y;
    const F t0z = (F(lo[2]) - org.z) * rdir.z, t1z = (F(hi[2]) - org.z) * rdir.z;
    const F near = max(max(min(t0x, t1x), min(t0y, t1y)), max(min(t0z, t1z), tmin));
    const F far = min(min(max(t0x, t1x), max(t0y, t1y)), min(max(t0z, t1z), tmax));
    return near <= far * F(kSlabRobust);
}

/// The object-space span of shape `i` of `kind` for K rays.
template <int K>
ShapeSpan<K> shape_span(const Data& d, PrimKind kind, std::size_t i, const RayK<K>& ray) {
    const ShapeData& s = d.shapes[shape_slot(kind)][i];
    RayK<K> o;
    o.org = transform_point<K>(s.world_to_object, ray.org);
    o.dir = transform_vector<K>(s.world_to_object, ray.dir);
    o.tmin = ray.tmin;
    o.tmax = ray.tmax;
    switch (kind) {
    case PrimKind::sphere:
        return intersect_sphere<K>(o, {0, 0, 0}, s.radius);
    case PrimKind::cylinder:
        return intersect_cylinder<K>(o, s.radius, s.height);
    default:
        return intersect_box<K>(o, s.half_size);
    }
}

// ---- one ray -------------------------------------------------------------------------------

/// One ray against the primitives of a leaf; ray.tmax shrinks to each closer hit. Returns whether
/// anything was hit (for kAny: at the first hit). Hit fields prim/kind refer to the kind arrays
/// (leaf order) until finish_hit maps them.
template <bool kAny>
bool leaf_hit1(const Data& d, std::uint32_t first, int count, PrimKind kind, Ray& ray,
               TriangleRay<1>& tri, Hit& hit) {
    bool found = false;
    if (kind == PrimKind::triangle) {
        for (int j = 0; j < count; j += kLeafLanes) {
            const std::size_t i = first + std::size_t(j);
            using V = Vec3v<kLeafLanes>;
            const V a{load_unaligned<kLeafLanes>(&d.x0[i]), load_unaligned<kLeafLanes>(&d.y0[i]),
                      load_unaligned<kLeafLanes>(&d.z0[i])};
            const V b{load_unaligned<kLeafLanes>(&d.x1[i]), load_unaligned<kLeafLanes>(&d.y1[i]),
                      load_unaligned<kLeafLanes>(&d.z1[i])};
            const V c{load_unaligned<kLeafLanes>(&d.x2[i]), load_unaligned<kLeafLanes>(&d.y2[i]),
                      load_unaligned<kLeafLanes>(&d.z2[i])};
            tri.tmax = ray.tmax;
            const auto h =
                intersect_triangles<kLeafLanes>(tri, first_lanes<kLeafLanes>(count - j), a, b, c);
            if (none(h.hit)) continue;
            if constexpr (kAny) return true;
            const float t = reduce_min(select(h.hit, h.t, vfloat<kLeafLanes>(kInf)));
            const int l = std::countr_zero(movemask(h.hit & (h.t == vfloat<kLeafLanes>(t))));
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
        const ShapeSpan<1> s = shape_span<1>(d, kind, i, ray);
        float t;
        Vec3 normal;
        if (!first_crossing<1>(s, ray.tmin, ray.tmax, t, normal)) continue;
        if constexpr (kAny) return true;
        ray.tmax = t;
        hit.t = t, hit.u = 0, hit.v = 0;
        hit.prim = std::int32_t(i);
        hit.kind = std::int32_t(kind);
        hit.ng = transform_normal<1>(d.shapes[shape_slot(kind)][i].world_to_object, normal);
        found = true;
    }
    return found;
}

Vec3 safe_rcp1(const Vec3& dir) {
    return {1.0f / safe_direction(dir.x), 1.0f / safe_direction(dir.y),
            1.0f / safe_direction(dir.z)};
}

/// Closest hit (or, kAny, any hit) from the root of the 8-wide tree: one ray tests all children of
/// a node at once and visits the hit ones nearest first, skipping any whose entry lies beyond the
/// closest hit.
template <bool kAny, bool kCount>
bool traverse_wide1(const Data& d, Ray& ray, Hit& hit, bvh::TraversalStats* stats) {
    using F = vfloat<bvh::kWide>;
    const Vec3 rdir = safe_rcp1(ray.dir);
    TriangleRay<1> tri(ray);
    const F ox(ray.org.x), oy(ray.org.y), oz(ray.org.z);
    const F rx(rdir.x), ry(rdir.y), rz(rdir.z);
    const F tmin(ray.tmin);
    // Offsets (in floats) of the near and far plane arrays of each axis in a WideNode, whose
    // planes are lo_x, lo_y, lo_z, hi_x, hi_y, hi_z at 0, 8, ..., 40.
    constexpr int kLo = 0, kHi = 3 * bvh::kWide;
    // The sign is rdir's: a direction of -0 has a negative reciprocal (safe_rcp1).
    const bool nx = std::signbit(ray.dir.x), ny = std::signbit(ray.dir.y),
               nz = std::signbit(ray.dir.z);
    const int near_x = nx ? kHi : kLo, far_x = nx ? kLo : kHi;
    const int near_y = (ny ? kHi : kLo) + bvh::kWide, far_y = (ny ? kLo : kHi) + bvh::kWide;
    const int near_z = (nz ? kHi : kLo) + 2 * bvh::kWide, far_z = (nz ? kLo : kHi) + 2 * bvh::kWide;
    struct Entry {
        std::uint32_t child, meta;
        float near;
    };
    Entry stack[bvh::kMaxDepth * bvh::kWide];
    int sp = 0;
    bool found = false;
    // The node in hand stays in registers; only the children not taken next go on the stack,
    // and the common cases (one or two children hit) need no sorting.
    Entry cur{0, 0, ray.tmin};
    for (;;) {
        if (cur.meta != 0) {
            const int count = int(cur.meta & 0xffu);
            PIPS_COUNT(prim_tests, std::uint64_t(count));
            if (leaf_hit1<kAny>(d, cur.child, count, PrimKind((cur.meta >> 8) & 0xffu), ray, tri,
                                hit)) {
                if constexpr (kAny) return true;
                found = true;
            }
        } else {
            const bvh::WideNode& n = d.wide[cur.child];
            PIPS_COUNT(node_visits, 1);
            // The near plane of each axis is the one the ray's direction meets first (lo for a
            // positive component), so no per-child min/max of the two slab distances is needed.
            const float* planes = reinterpret_cast<const float*>(&n);
            const F near = max(max((load<bvh::kWide>(planes + near_x) - ox) * rx,
                                   (load<bvh::kWide>(planes + near_y) - oy) * ry),
                               max((load<bvh::kWide>(planes + near_z) - oz) * rz, tmin));
            const F far = min(min((load<bvh::kWide>(planes + far_x) - ox) * rx,
                                  (load<bvh::kWide>(planes + far_y) - oy) * ry),
                              min((load<bvh::kWide>(planes + far_z) - oz) * rz, F(ray.tmax)));
            std::uint32_t bits = movemask(near <= far * F(kSlabRobust));
            if (bits) {
                alignas(32) float dist[bvh::kWide];
                store(dist, near);
                int c = std::countr_zero(bits);
                bits &= bits - 1;
                cur = {n.child[c], n.meta[c], dist[c]};
                if (!bits) continue; // one child hit: go straight on
                c = std::countr_zero(bits);
                bits &= bits - 1;
                Entry other{n.child[c], n.meta[c], dist[c]};
                if (other.near < cur.near) std::swap(other, cur);
                if (!bits) { // two: the nearer next, the other on the stack
                    stack[sp++] = other;
                    continue;
                }
                // More: push all but the nearest, farthest first (insertion by distance).
                const int base = sp;
                stack[sp++] = other;
                do {
                    c = std::countr_zero(bits);
                    bits &= bits - 1;
                    Entry x{n.child[c], n.meta[c], dist[c]};
                    if (x.near < cur.near) std::swap(x, cur);
                    int k = sp++;
                    while (k > base && stack[k - 1].near < x.near) stack[k] = stack[k - 1], --k;
                    stack[k] = x;
                } while (bits);
                continue;
            }
        }
        // Pop the next entry that may still be nearer than the closest hit.
        do {
            if (sp == 0) return found;
            cur = stack[--sp];
        } while (cur.near > ray.tmax);
    }
}

/// traverse_wide1 from the root, counting into *stats when stats is not null.
template <bool kAny>
bool trace1(const Data& d, Ray& ray, Hit& hit, bvh::TraversalStats* stats) {
    return stats ? traverse_wide1<kAny, true>(d, ray, hit, stats)
                 : traverse_wide1<kAny, false>(d, ray, hit, stats);
}

/// Hits of K rays that found nothing: t = tmax, prim -1.
template <int K>
HitK<K> miss_hits(const vfloat<K>& tmax) {
    HitK<K> h;
    h.t = tmax, h.u = vfloat<K>(0.0f), h.v = vfloat<K>(0.0f);
    h.prim = vint<K>(-1), h.kind = vint<K>(0);
    h.ng = {vfloat<K>(0.0f), vfloat<K>(0.0f), vfloat<K>(0.0f)};
    return h;
}

/// Maps a hit's leaf-order index to its input index and completes its unit normal.
/// The (kind, prim) a hit on leaf `leaf`, primitive `prim` of CSG tree `tree` reports.
void resolve_csg(const Data& d, std::int32_t tree, std::int32_t leaf, std::int32_t prim,
                 std::int32_t& kind_out, std::int32_t& prim_out) {
    const csg::Leaf& l = d.csg[std::size_t(tree)].leaves()[std::size_t(leaf)];
    const bool triangles = l.kind == csg::LeafKind::mesh || l.kind == csg::LeafKind::surface;
    kind_out = std::int32_t(l.source_kind);
    prim_out = l.source_prim + (triangles ? prim : 0);
}

void finish_hit(const Data& d, Hit& h) {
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

// ---- packets -------------------------------------------------------------------------------

/// K rays against the primitives of a leaf; `live` are the lanes that may reach it. Closest hit:
/// tmax and hit shrink per lane. Any hit: occluded lanes join `occluded` and leave `active`;
/// returns true when no active lane is left. Closest hit: returns whether some lane hit.
template <int K, bool kAny>
bool leaf_packet(const Data& d, std::uint32_t first, int prims, PrimKind kind, const RayK<K>& rays,
                 TriangleRay<K>& tri, vbool<K> live, vbool<K>& active, vfloat<K>& tmax,
                 HitK<K>& hit, vbool<K>& occluded) {
    bool shrank = false;
    using F = vfloat<K>;
    // With one permutation for all lanes (coherent packets), the coordinate arrays are picked
    // once for the leaf, in local pointers the compiler keeps in registers.
    const float* p[9] = {};
    if (kind == PrimKind::triangle && tri.uniform_kz >= 0) {
        const float* const v0[3] = {d.x0.data(), d.y0.data(), d.z0.data()};
        const float* const v1[3] = {d.x1.data(), d.y1.data(), d.z1.data()};
        const float* const v2[3] = {d.x2.data(), d.y2.data(), d.z2.data()};
        const int axes[3] = {tri.uniform_kx, tri.uniform_ky, tri.uniform_kz};
        for (int k = 0; k < 3; ++k)
            p[k] = v0[axes[k]], p[3 + k] = v1[axes[k]], p[6 + k] = v2[axes[k]];
    }
    for (int j = 0; j < prims; ++j) {
        const std::size_t i = first + std::size_t(j);
        vbool<K> got;
        F t;
        if (kind == PrimKind::triangle) {
            tri.tmax = tmax;
            const TriangleHit<K> h =
                p[0] ? intersect_triangle_permuted<K>(tri, live, {p[0][i], p[1][i], p[2][i]},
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
            if constexpr (kAny) {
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
            const ShapeSpan<K> s = shape_span<K>(d, kind, i, r);
            Vec3v<K> normal;
            got = live & first_crossing<K>(s, rays.tmin, tmax, t, normal);
            if (none(got)) continue;
            if constexpr (!kAny) {
                const Vec3v<K> ng =
                    transform_normal<K>(d.shapes[shape_slot(kind)][i].world_to_object, normal);
                hit.ng = select(got, ng, hit.ng);
                hit.u = select(got, F(0.0f), hit.u);
                hit.v = select(got, F(0.0f), hit.v);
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

/// A coherent packet (one octant of directions) through the 8-wide tree. The packet's rays lie
/// in a frustum: per axis, their origins span [omin, omax] and their reciprocal directions
/// [rmin, rmax], so a child box's slab distances over all rays are bounded by the near plane's
/// offset from the farthest origin and the far plane's from the nearest, times both extreme
/// reciprocals. One 8-wide test of those bounds culls the children that no ray can hit, and
/// orders the rest by the bound on their entry distance, as one ray would. Rounding is monotone,
/// so the bounds hold for the rounded per-lane distances too: a child that some lane's own box
/// test accepts always passes the frustum test. Lanes are tested one by one only at leaves: when
/// a leaf is popped, the lanes whose own box test accepts it (against their current closest hit)
/// test its primitives, and no others. (Testing the lanes at inner children too cost more than it
/// saved: 0.8x on the card pile's camera rays; without the test at leaves, the loose frustum of
/// shadow rays from spread origins tested 60 triangles per ray on the 1M-triangle pile instead of
/// ~15.) Embree's coherent packet path traverses with a frustum too.
template <int K, bool kAny, bool kCount>
void traverse_packet_wide(const Data& d, const RayK<K>& rays, vbool<K> active, HitK<K>& hit,
                          vbool<K>& occluded, bvh::TraversalStats* stats) {
    using F = vfloat<K>;
    using F8 = vfloat<bvh::kWide>;
    const Vec3v<K> rdir = safe_rcp<K>(rays.dir);
    TriangleRay<K> tri(rays);
    tri.use_uniform_permutation(active);
    F tmax = rays.tmax;
    const int first = std::countr_zero(movemask(active));
    const Vec3 lead = lane(rays.dir, first), lead_org = lane(rays.org, first);
    const F pinf(kInf), ninf(-kInf);
    bool neg[3];
    F8 near_org[3], far_org[3], rmin[3], rmax[3];
    for (int k = 0; k < 3; ++k) {
        neg[k] = std::signbit(lead[k]); // rdir's sign, as coherent() groups the lanes
        // Camera packets share one origin: no reductions needed.
        const float omin =
            tri.shared_origin ? lead_org[k] : reduce_min(select(active, rays.org[k], pinf));
        const float omax =
            tri.shared_origin ? lead_org[k] : reduce_max(select(active, rays.org[k], ninf));
        near_org[k] = F8(neg[k] ? omin : omax);
        far_org[k] = F8(neg[k] ? omax : omin);
        rmin[k] = F8(reduce_min(select(active, rdir[k], pinf)));
        rmax[k] = F8(reduce_max(select(active, rdir[k], ninf)));
    }
    const F8 tmin(reduce_min(select(active, rays.tmin, pinf)));
    float far_bound = reduce_max(select(active, tmax, ninf));
    struct Entry {
        std::uint32_t child, meta;
        float near;
        std::uint32_t box; ///< a leaf's box: its parent's wide index times 8 plus its slot
    };
    Entry stack[bvh::kMaxDepth * bvh::kWide];
    int sp = 0;
    stack[sp++] = {0, 0, -kInf, 0};
    while (sp > 0) {
        const Entry e = stack[--sp];
        if (e.near > far_bound) continue;
        if (e.meta != 0) {
            // The lanes whose own box test accepts the leaf, tested now rather than when it was
            // pushed: with the closest hits found since, against a shorter tmax, and not at all
            // for a leaf the frustum's far bound has culled by then.
            const bvh::WideNode& parent = d.wide[e.box >> 3];
            const int c = int(e.box & 7u);
            const float clo[3] = {parent.lo_x[c], parent.lo_y[c], parent.lo_z[c]};
            const float chi[3] = {parent.hi_x[c], parent.hi_y[c], parent.hi_z[c]};
            const vbool<K> live = active & box_hit<K>(clo, chi, rays.org, rdir, rays.tmin, tmax);
            if (none(live)) continue;
            const int count = int(e.meta & 0xffu);
            PIPS_COUNT(packet_steps, 1);
            PIPS_COUNT(active_lanes, std::uint64_t(pips::count(live)));
            PIPS_COUNT(prim_tests, std::uint64_t(count) * std::uint64_t(pips::count(live)));
            if (leaf_packet<K, kAny>(d, e.child, count, PrimKind((e.meta >> 8) & 0xffu), rays, tri,
                                     live, active, tmax, hit, occluded)) {
                // Any hit: no lane left. Closest hit: the bound tightens only after a hit.
                if constexpr (kAny)
                    return;
                else
                    far_bound = reduce_max(select(active, tmax, ninf));
            }
            continue;
        }
        const bvh::WideNode& n = d.wide[e.child];
        PIPS_COUNT(packet_steps, 1);
        PIPS_COUNT(node_visits, std::uint64_t(count(active)));
        PIPS_COUNT(active_lanes, std::uint64_t(count(active)));
        const float* lo[3] = {n.lo_x, n.lo_y, n.lo_z};
        const float* hi[3] = {n.hi_x, n.hi_y, n.hi_z};
        F8 t_near = tmin, t_far(far_bound);
        for (int k = 0; k < 3; ++k) {
            const F8 a = load<bvh::kWide>(neg[k] ? hi[k] : lo[k]) - near_org[k];
            const F8 b = load<bvh::kWide>(neg[k] ? lo[k] : hi[k]) - far_org[k];
            t_near = max(t_near, min(a * rmin[k], a * rmax[k]));
            t_far = min(t_far, max(b * rmin[k], b * rmax[k]));
        }
        std::uint32_t bits = movemask(t_near <= t_far * F8(kSlabRobust));
        if (!bits) continue;
        alignas(32) float dist[bvh::kWide];
        store(dist, t_near);
        // Push the hit children farthest first (insertion by distance), nearest on top.
        const int base = sp;
        while (bits) {
            const int c = std::countr_zero(bits);
            bits &= bits - 1;
            Entry x{n.child[c], n.meta[c], dist[c], e.child * 8u + std::uint32_t(c)};
            int k = sp++;
            while (k > base && stack[k - 1].near < x.near) stack[k] = stack[k - 1], --k;
            stack[k] = x;
        }
    }
}

/// traverse_packet_wide from the root, counting into *stats when stats is not null.
template <int K, bool kAny>
void trace_packet(const Data& d, const RayK<K>& rays, const vbool<K>& active, HitK<K>& hit,
                  vbool<K>& occluded, bvh::TraversalStats* stats) {
    if (stats)
        traverse_packet_wide<K, kAny, true>(d, rays, active, hit, occluded, stats);
    else
        traverse_packet_wide<K, kAny, false>(d, rays, active, hit, occluded, stats);
}

/// Whether the active rays share one octant of directions. Packets that do not (incoherent rays,
/// random bounces) lose to single rays in the packet kernel, which visits the union of the
/// lanes' paths: the kernels trace those one ray at a time (measured: docs/bvh.md).
template <int K>
bool coherent(const RayK<K>& rays, const vbool<K>& active) {
    const std::uint32_t live = movemask(active);
    const int lead = std::countr_zero(live);
    for (int k = 0; k < 3; ++k) {
        // The sign bit, as safe_rcp keeps it: -0 counts as negative.
        const std::uint32_t neg =
            movemask(copysign(vfloat<K>(1.0f), rays.dir[k]) < vfloat<K>(0.0f)) & live;
        if (neg != ((neg >> lead) & 1u ? live : 0u)) return false;
    }
    return true;
}

/// finish_hit for a packet: the leaf tests left every hit lane's unnormalized normal in hit.ng;
/// the lanes normalize it together and gather their input ids (shape lanes, rare, one by one).
template <int K>
void finish_packet(const Data& d, HitK<K>& hit, const vbool<K>& found) {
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

} // namespace

Geometry::Geometry() : data_(std::make_unique<Data>()) {}
Geometry::Geometry(Geometry&&) noexcept = default;
Geometry& Geometry::operator=(Geometry&&) noexcept = default;
Geometry::~Geometry() = default;

Geometry Geometry::build(const GeometryInput& input, const bvh::Config& config,
                         bvh::BuildReport* report) {
    const auto start = std::chrono::steady_clock::now();
    Geometry g;
    Data& d = *g.data_;
    d.config = config;
    d.config.max_leaf_size = std::clamp(config.max_leaf_size, 1, 255);

    std::vector<bvh::PrimRef> refs;
    refs.reserve(input.triangles.size() + input.spheres.size() + input.cylinders.size() +
                 input.boxes.size());
    auto finite = [](const Vec3& v) { return std::isfinite(v.x + v.y + v.z); };
    for (std::size_t i = 0; i < input.triangles.size(); ++i) {
        const TriangleInput& t = input.triangles[i];
        // A non-finite vertex would vanish from the bounds (fmin skips NaN): drop the triangle.
        if (!finite(t.v0) || !finite(t.v1) || !finite(t.v2)) continue;
        AABB b = AABB::of_point(t.v0);
        b.extend(t.v1).extend(t.v2);
        refs.push_back({b, kind_tag(PrimKind::triangle), std::uint32_t(i)});
    }
    auto shape_bounds = [](const Affine& m, const Vec3& half) {
        return transform_bounds(m, AABB{-half, half});
    };
    for (std::size_t i = 0; i < input.spheres.size(); ++i) {
        const float r = input.spheres[i].radius;
        refs.push_back({shape_bounds(input.spheres[i].object_to_world, {r, r, r}),
                        kind_tag(PrimKind::sphere), std::uint32_t(i)});
    }
    for (std::size_t i = 0; i < input.cylinders.size(); ++i) {
        const CylinderInput& c = input.cylinders[i];
        refs.push_back({shape_bounds(c.object_to_world, {c.radius, 0.5f * c.height, c.radius}),
                        kind_tag(PrimKind::cylinder), std::uint32_t(i)});
    }
    for (std::size_t i = 0; i < input.boxes.size(); ++i) {
        refs.push_back({shape_bounds(input.boxes[i].object_to_world, input.boxes[i].size * 0.5f),
                        kind_tag(PrimKind::box), std::uint32_t(i)});
    }

    for (std::size_t i = 0; i < input.csg.size(); ++i)
        if (!input.csg[i].nodes().empty())
            refs.push_back({input.csg[i].bounds(), kind_tag(PrimKind::csg), std::uint32_t(i)});

    bvh::Tree tree = bvh::build_tree(std::move(refs), d.config);
    // Sized once: growing nine arrays by push_back costs page faults and copies.
    const std::size_t n_tri = input.triangles.size() + kLeafLanes;
    for (auto* a : {&d.x0, &d.y0, &d.z0, &d.x1, &d.y1, &d.z1, &d.x2, &d.y2, &d.z2})
        a->reserve(n_tri);
    d.triangle_id.reserve(input.triangles.size());
    d.normal.reserve(input.triangles.size());
    // Lay the primitives out in leaf order, per kind, and point each leaf at its kind array.
    for (bvh::Node& n : tree.nodes) {
        if (!n.is_leaf()) continue;
        const std::uint32_t first = n.first;
        const auto kind = PrimKind(n.kind());
        if (kind == PrimKind::triangle) {
            n.first = std::uint32_t(d.triangle_id.size());
            for (int j = 0; j < n.count(); ++j) {
                const std::uint32_t id = tree.order[first + std::uint32_t(j)].index;
                const TriangleInput& t = input.triangles[id];
                d.x0.push_back(t.v0.x), d.y0.push_back(t.v0.y), d.z0.push_back(t.v0.z);
                d.x1.push_back(t.v1.x), d.y1.push_back(t.v1.y), d.z1.push_back(t.v1.z);
                d.x2.push_back(t.v2.x), d.y2.push_back(t.v2.y), d.z2.push_back(t.v2.z);
                d.triangle_id.push_back(std::int32_t(id));
                d.normal.push_back(triangle_normal(t));
            }
        } else if (kind == PrimKind::csg) {
            n.first = std::uint32_t(d.csg.size());
            for (int j = 0; j < n.count(); ++j)
                d.csg.push_back(input.csg[tree.order[first + std::uint32_t(j)].index]);
        } else {
            const int slot = shape_slot(kind);
            n.first = std::uint32_t(d.shapes[slot].size());
            for (int j = 0; j < n.count(); ++j) {
                const std::uint32_t id = tree.order[first + std::uint32_t(j)].index;
                ShapeData s;
                if (kind == PrimKind::sphere) {
                    s.world_to_object = input.spheres[id].object_to_world.inverse();
                    s.radius = input.spheres[id].radius;
                } else if (kind == PrimKind::cylinder) {
                    s.world_to_object = input.cylinders[id].object_to_world.inverse();
                    s.radius = input.cylinders[id].radius;
                    s.height = input.cylinders[id].height;
                } else {
                    s.world_to_object = input.boxes[id].object_to_world.inverse();
                    s.half_size = input.boxes[id].size * 0.5f;
                }
                d.shapes[slot].push_back(s);
                d.shape_id[slot].push_back(std::int32_t(id));
            }
        }
    }
    d.triangles = d.triangle_id.size();
    d.shape_total = d.shapes[0].size() + d.shapes[1].size() + d.shapes[2].size();
    // Padding so that a leaf's 8-lane loads stay inside the arrays (masked lanes read zeros).
    for (auto* a : {&d.x0, &d.y0, &d.z0, &d.x1, &d.y1, &d.z1, &d.x2, &d.y2, &d.z2})
        a->resize(a->size() + kLeafLanes, 0.0f);
    if (!tree.nodes.empty()) d.bounds = tree.nodes[0].bounds();

    if (report) {
        report->sah_cost = bvh::sah_cost(tree, d.config);
        report->nodes = tree.nodes.size();
        report->leaves = 0;
        std::size_t in_leaves = 0;
        for (const bvh::Node& n : tree.nodes)
            if (n.is_leaf()) ++report->leaves, in_leaves += std::size_t(n.count());
        report->depth = tree.depth;
        report->mean_leaf_size = report->leaves ? double(in_leaves) / double(report->leaves) : 0;
    }
    d.wide = bvh::collapse_wide(tree.nodes);
    if (report)
        report->build_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
    return g;
}

Hit Geometry::intersect1(const Ray& ray, bvh::TraversalStats* stats) const {
    if (stats) stats->rays += 1;
    const bool valid = finite_rays<1>(ray);
    Hit h = miss_hits<1>(valid ? ray.tmax : kInf);
    if (data_->wide.empty() || !valid) return h;
    Ray r = ray;
    trace1<false>(*data_, r, h, stats);
    finish_hit(*data_, h);
    return h;
}

bvh::TraversalStats Geometry::count1(const Ray& ray) const {
    bvh::TraversalStats s;
    s.rays = 1;
    if (data_->wide.empty() || !finite_rays<1>(ray)) return s;
    Ray r = ray;
    Hit h = miss_hits<1>(ray.tmax);
    trace1<false>(*data_, r, h, &s);
    return s;
}

bool Geometry::occluded1(const Ray& ray, bvh::TraversalStats* stats) const {
    if (stats) stats->rays += 1;
    if (data_->wide.empty() || !finite_rays<1>(ray)) return false;
    Ray r = ray;
    Hit h;
    return trace1<true>(*data_, r, h, stats);
}

template <int K>
HitK<K> Geometry::intersect(const RayK<K>& rays, const vbool<K>& active,
                            bvh::TraversalStats* stats) const {
    const vbool<K> live = active & finite_rays<K>(rays);
    HitK<K> h = miss_hits<K>(select(live, rays.tmax, vfloat<K>(kInf)));
    if (stats) stats->rays += std::uint64_t(count(live));
    if (data_->wide.empty() || none(live)) return h;
    if (!coherent<K>(rays, live)) {
        Ray one[K];
        split_rays<K>(rays, one);
        alignas(64) float t[K], u[K], v[K], nx[K], ny[K], nz[K];
        alignas(64) std::int32_t prim[K], kind[K];
        store(t, h.t), store(u, h.u), store(v, h.v), store(nx, h.ng.x), store(ny, h.ng.y);
        store(nz, h.ng.z), store(prim, h.prim), store(kind, h.kind);
        for (std::uint32_t bits = movemask(live); bits; bits &= bits - 1) {
            const int l = std::countr_zero(bits);
            Hit hit = miss_hits<1>(one[l].tmax);
            trace1<false>(*data_, one[l], hit, stats);
            finish_hit(*data_, hit);
            t[l] = hit.t, u[l] = hit.u, v[l] = hit.v, prim[l] = hit.prim, kind[l] = hit.kind;
            nx[l] = hit.ng.x, ny[l] = hit.ng.y, nz[l] = hit.ng.z;
        }
        h.t = load<K>(t), h.u = load<K>(u), h.v = load<K>(v), h.prim = load<K>(prim);
        h.kind = load<K>(kind), h.ng = {load<K>(nx), load<K>(ny), load<K>(nz)};
        return h;
    }
    vbool<K> unused = live & !live;
    trace_packet<K, false>(*data_, rays, live, h, unused, stats);
    finish_packet<K>(*data_, h, float_mask(h.prim >= vint<K>(0)) & live);
    return h;
}

template <int K>
vbool<K> Geometry::occluded(const RayK<K>& rays, const vbool<K>& active,
                            bvh::TraversalStats* stats) const {
    const vbool<K> live = active & finite_rays<K>(rays);
    vbool<K> result = live & !live;
    if (stats) stats->rays += std::uint64_t(count(live));
    if (data_->wide.empty() || none(live)) return result;
    if (!coherent<K>(rays, live)) {
        Ray one[K];
        split_rays<K>(rays, one);
        alignas(64) float flags[K] = {};
        for (std::uint32_t bits = movemask(live); bits; bits &= bits - 1) {
            const int l = std::countr_zero(bits);
            Hit unused_hit;
            flags[l] = trace1<true>(*data_, one[l], unused_hit, stats) ? 1.0f : 0.0f;
        }
        return live & (load<K>(flags) == vfloat<K>(1.0f));
    }
    HitK<K> h = miss_hits<K>(rays.tmax);
    trace_packet<K, true>(*data_, rays, live, h, result, stats);
    return result;
}

namespace {

/// A stream's rays regrouped by the octant of their direction, so that packets that would mix
/// octants (and fall back to single rays) are coherent: each octant's rays in their own order,
/// each group padded to whole packets with rays that trace nothing (NaN origin).
struct OctantBins {
    RayStream rays;
    std::vector<std::uint32_t> source; ///< per binned ray, its index in the stream; ~0u: padding

    /// False (and nothing binned) when the stream's rays all share one octant.
    bool bin(const RayStream& in) {
        const std::size_t n = in.size();
        std::size_t counts[8] = {};
        thread_local std::vector<std::uint8_t> octant;
        octant.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const int o = int(std::signbit(in.dx[i])) | int(std::signbit(in.dy[i])) << 1 |
                          int(std::signbit(in.dz[i])) << 2;
            octant[i] = std::uint8_t(o);
            ++counts[o];
        }
        int used = 0;
        for (std::size_t c : counts) used += c > 0;
        if (used <= 1) return false;
        std::size_t start[8];
        std::size_t total = 0;
        for (int o = 0; o < 8; ++o) {
            start[o] = total;
            total += (counts[o] + W - 1) / W * W;
        }
        source.assign(total, ~0u);
        for (std::size_t i = 0; i < n; ++i) source[start[octant[i]]++] = std::uint32_t(i);
        rays.clear();
        rays.reserve(total);
        const float nan = std::numeric_limits<float>::quiet_NaN();
        for (const std::uint32_t i : source)
            rays.push(i == ~0u ? Ray{{nan, nan, nan}, {1, 1, 1}, 0.0f, 0.0f} : in.ray(i));
        return true;
    }
};

} // namespace

void Geometry::intersect(const RayStream& rays, HitStream& hits, bvh::TraversalStats* stats) const {
    hits.resize(rays.padded_size());
    thread_local OctantBins bins;
    thread_local HitStream binned;
    if (!bins.bin(rays)) return intersect(rays, 0, rays.size(), hits, stats);
    binned.resize(bins.rays.padded_size());
    intersect(bins.rays, 0, bins.rays.size(), binned, stats);
    for (std::size_t j = 0; j < bins.source.size(); ++j) {
        const std::uint32_t i = bins.source[j];
        if (i == ~0u) continue;
        hits.t[i] = binned.t[j], hits.u[i] = binned.u[j], hits.v[i] = binned.v[j];
        hits.ngx[i] = binned.ngx[j], hits.ngy[i] = binned.ngy[j], hits.ngz[i] = binned.ngz[j];
        hits.prim[i] = binned.prim[j], hits.kind[i] = binned.kind[j];
    }
}

void Geometry::occluded(const RayStream& rays, std::vector<std::uint8_t>& out,
                        bvh::TraversalStats* stats) const {
    out.assign(rays.padded_size(), 0);
    thread_local OctantBins bins;
    thread_local std::vector<std::uint8_t> binned;
    if (!bins.bin(rays)) return occluded(rays, 0, rays.size(), out, stats);
    binned.assign(bins.rays.padded_size(), 0);
    occluded(bins.rays, 0, bins.rays.size(), binned, stats);
    for (std::size_t j = 0; j < bins.source.size(); ++j)
        if (bins.source[j] != ~0u) out[bins.source[j]] = binned[j];
}

void Geometry::intersect(const RayStream& rays, std::size_t first, std::size_t last,
                         HitStream& hits, bvh::TraversalStats* stats) const {
    for (std::size_t i = first; i < std::min(last, rays.size()); i += W)
        hits.store(i, intersect<W>(rays.packet<W>(i),
                                   rays.active<W>(i) & first_lanes<W>(int(last - i)), stats));
}

void Geometry::occluded(const RayStream& rays, std::size_t first, std::size_t last,
                        std::vector<std::uint8_t>& out, bvh::TraversalStats* stats) const {
    for (std::size_t i = first; i < std::min(last, rays.size()); i += W) {
        const vbool<W> active = rays.active<W>(i) & first_lanes<W>(int(last - i));
        const std::uint32_t bits = movemask(occluded<W>(rays.packet<W>(i), active, stats));
        for (int l = 0; l < W; ++l) out[i + std::size_t(l)] = (bits >> l) & 1u;
    }
}

AABB Geometry::bounds() const {
    return data_->bounds;
}
std::size_t Geometry::triangle_count() const {
    return data_->triangles;
}
std::size_t Geometry::shape_count() const {
    return data_->shape_total;
}

template HitK<8> Geometry::intersect<8>(const RayK<8>&, const vbool<8>&,
                                        bvh::TraversalStats*) const;
template vbool<8> Geometry::occluded<8>(const RayK<8>&, const vbool<8>&,
                                        bvh::TraversalStats*) const;
#if defined(__AVX512F__)
template HitK<16> Geometry::intersect<16>(const RayK<16>&, const vbool<16>&,
                                          bvh::TraversalStats*) const;
template vbool<16> Geometry::occluded<16>(const RayK<16>&, const vbool<16>&,
                                          bvh::TraversalStats*) const;
#endif

} // namespace pips
