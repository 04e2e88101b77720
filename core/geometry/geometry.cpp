#include "core/geometry/geometry.h"

#include <bit>
#include <chrono>
#include <cmath>

#include "core/bvh/build.h"
#include "core/bvh/depth_bound.h"
#include "core/bvh/traverse_group.h"
#include "core/bvh/traverse_packet.h"
#include "core/bvh/traverse_single.h"
#include "core/bvh/wide.h"
#include "core/geometry/hit_finish.h"
#include "core/geometry/leaf_intersect.h"
#include "core/geometry/octants.h"
#include "core/geometry/shape_data.h"
#include "core/geometry/triangle.h"

namespace pips {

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
    /// For transmit (set_transmission): the table by input index, and its entries in leaf order.
    bool transmits = false;
    Transmission pass;
    std::vector<Vec3> triangle_pass, shape_pass[3];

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
static_assert(std::uint32_t(PrimKind::triangle) == bvh::kTriangleKind,
              "the builder's spatial splits cut the references of kind tag 0: triangles");

/// One ray from the root of the wide tree, closest hit (or, kAny, any hit) into `hit`.
template <bool kAny, bool kCount>
bool traverse1(const Data& d, Ray& ray, Hit& hit, bvh::TraversalStats* stats) {
    TriangleRay<1> tri(ray);
    const PermutedVertices vertices(d, tri.kx, tri.ky, tri.kz);
    auto leaf = [&](std::uint32_t first, int count, std::uint32_t kind) {
        return leaf_hit1<kAny>(d, first, count, PrimKind(kind), ray, tri, vertices, hit);
    };
    return bvh::traverse_single<kAny, kCount>(d.wide.data(), ray, leaf, stats);
}

/// traverse1, counting into *stats when stats is not null.
template <bool kAny>
bool trace1(const Data& d, Ray& ray, Hit& hit, bvh::TraversalStats* stats) {
    return stats ? traverse1<kAny, true>(d, ray, hit, stats)
                 : traverse1<kAny, false>(d, ray, hit, stats);
}

/// A coherent packet from the root of the wide tree: closest hits into `hit`, or (kAny) the
/// occluded lanes into `occluded`.
template <int K, bool kAny, bool kCount>
void traverse_packet(const Data& d, const RayK<K>& rays, const vbool<K>& active, HitK<K>& hit,
                     vbool<K>& occluded, bvh::TraversalStats* stats) {
    TriangleRay<K> tri(rays);
    tri.use_uniform_permutation(active);
    auto leaf = [&](std::uint32_t first, int count, std::uint32_t kind, const vbool<K>& live,
                    vbool<K>& lanes, vfloat<K>& tmax) {
        return leaf_packet<K, kAny>(d, first, count, PrimKind(kind), rays, tri, live, lanes, tmax,
                                    hit, occluded);
    };
    bvh::traverse_packet<K, kAny, kCount>(d.wide.data(), rays, active, tri.shared_origin, leaf,
                                          stats);
}

/// Coherent packets rays[0, n) of one octant from the root together (bvh::traverse_group):
/// closest hits into hit[0, n), or (kAny) the occluded lanes into occluded[0, n).
template <int K, bool kAny, bool kCount>
void traverse_group(const Data& d, const RayK<K>* rays, vbool<K>* live, int n, HitK<K>* hit,
                    vbool<K>* occluded, bvh::TraversalStats* stats) {
    TriangleRay<K> tri[kGroup];
    bool shared[kGroup];
    for (int p = 0; p < n; ++p) {
        tri[p] = TriangleRay<K>(rays[p]);
        tri[p].use_uniform_permutation(live[p]);
        shared[p] = tri[p].shared_origin;
    }
    auto leaf = [&](int p, std::uint32_t first, int count, std::uint32_t kind,
                    const vbool<K>& lanes_live, vbool<K>& lanes, vfloat<K>& tmax) {
        return leaf_packet<K, kAny>(d, first, count, PrimKind(kind), rays[p], tri[p], lanes_live,
                                    lanes, tmax, hit[p], occluded[p]);
    };
    bvh::traverse_group<K, kGroup, kAny, kCount>(d.wide.data(), rays, live, n, shared, leaf, stats);
}

/// A coherent packet of shadow segments from the root, any hit, for Geometry::transmit: the
/// leaves multiply pass->through (leaf_packet with kThrough) and occlude the lanes left dark.
template <int K>
void traverse_transmit(const Data& d, const RayK<K>& rays, const vbool<K>& active,
                       vbool<K>& occluded, Passing<K>& pass) {
    TriangleRay<K> tri(rays);
    tri.use_uniform_permutation(active);
    HitK<K> unused_hit = miss_hits<K>(rays.tmax);
    auto leaf = [&](std::uint32_t first, int count, std::uint32_t kind, const vbool<K>& live,
                    vbool<K>& lanes, vfloat<K>& tmax) {
        return leaf_packet<K, true, Data, true>(d, first, count, PrimKind(kind), rays, tri, live,
                                                lanes, tmax, unused_hit, occluded, &pass);
    };
    bvh::traverse_packet<K, true, false>(d.wide.data(), rays, active, tri.shared_origin, leaf,
                                         nullptr);
}

/// traverse_packet, counting into *stats when stats is not null.
template <int K, bool kAny>
void trace_packet(const Data& d, const RayK<K>& rays, const vbool<K>& active, HitK<K>& hit,
                  vbool<K>& occluded, bvh::TraversalStats* stats) {
    if (stats)
        traverse_packet<K, kAny, true>(d, rays, active, hit, occluded, stats);
    else
        traverse_packet<K, kAny, false>(d, rays, active, hit, occluded, stats);
}

/// The closest hits of a packet whose rays do not share an octant, one ray at a time.
template <int K>
HitK<K> intersect_singly(const Data& d, const RayK<K>& rays, const vbool<K>& live, HitK<K> h,
                         bvh::TraversalStats* stats) {
    Ray one[K];
    split_rays<K>(rays, one);
    alignas(64) float t[K], u[K], v[K], nx[K], ny[K], nz[K];
    alignas(64) std::int32_t prim[K], kind[K];
    store(t, h.t), store(u, h.u), store(v, h.v), store(nx, h.ng.x), store(ny, h.ng.y);
    store(nz, h.ng.z), store(prim, h.prim), store(kind, h.kind);
    for (std::uint32_t bits = movemask(live); bits; bits &= bits - 1) {
        const int l = std::countr_zero(bits);
        Hit hit = miss_hits<1>(one[l].tmax);
        trace1<false>(d, one[l], hit, stats);
        finish_hit(d, hit);
        t[l] = hit.t, u[l] = hit.u, v[l] = hit.v, prim[l] = hit.prim, kind[l] = hit.kind;
        nx[l] = hit.ng.x, ny[l] = hit.ng.y, nz[l] = hit.ng.z;
    }
    h.t = load<K>(t), h.u = load<K>(u), h.v = load<K>(v), h.prim = load<K>(prim);
    h.kind = load<K>(kind), h.ng = {load<K>(nx), load<K>(ny), load<K>(nz)};
    return h;
}

/// The occluded lanes of a packet whose rays do not share an octant, one ray at a time.
template <int K>
vbool<K> occluded_singly(const Data& d, const RayK<K>& rays, const vbool<K>& live,
                         bvh::TraversalStats* stats) {
    Ray one[K];
    split_rays<K>(rays, one);
    alignas(64) float flags[K] = {};
    for (std::uint32_t bits = movemask(live); bits; bits &= bits - 1) {
        const int l = std::countr_zero(bits);
        Hit unused_hit;
        flags[l] = trace1<true>(d, one[l], unused_hit, stats) ? 1.0f : 0.0f;
    }
    return live & (load<K>(flags) == vfloat<K>(1.0f));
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
    // Triangles kept: a spatial split may store one in several leaves (triangle_count counts it
    // once).
    const std::size_t triangles_kept = refs.size();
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

    bvh::Tree tree = bvh::build_tree(std::move(refs), d.config, input.triangles);
    bvh::bound_depth(tree); // the kernels' stacks hold kMaxDepth levels
    // Sized once: growing nine arrays by push_back costs page faults and copies. Triangle
    // references: the kept triangles plus the duplicates of spatial splits (only triangles are
    // split, so every duplicate is one).
    const std::size_t tri_refs = triangles_kept + (tree.order.size() - tree.primitives);
    for (auto* a : {&d.x0, &d.y0, &d.z0, &d.x1, &d.y1, &d.z1, &d.x2, &d.y2, &d.z2})
        a->reserve(tri_refs + kLeafLanes);
    d.triangle_id.reserve(tri_refs);
    d.normal.reserve(tri_refs);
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
    d.triangles = triangles_kept;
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
        report->primitives = tree.primitives;
        report->references = tree.order.size();
        report->duplicates = tree.order.size() - tree.primitives;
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
    if (!coherent<K>(rays, live)) return intersect_singly<K>(*data_, rays, live, h, stats);
    vbool<K> unused = live & !live;
    trace_packet<K, false>(*data_, rays, live, h, unused, stats);
    finish_packet<K>(*data_, h, float_mask(h.prim >= vint<K>(0)) & live);
    return h;
}

namespace {

/// Geometry::intersect_group (kAny false: closest hits into hits) and occluded_group (kAny:
/// the occluded lanes into occluded): the packets that share the first coherent packet's
/// octant go together; the others, and packets that mix octants, through g's single-packet
/// entry points.
template <bool kAny>
void trace_group(const Geometry& g, const Data& d, const RayK<W>* rays, const vbool<W>* active,
                 int n, HitK<W>* hits, vbool<W>* occluded, bvh::TraversalStats* stats) {
    RayK<W> group[kGroup];
    vbool<W> live[kGroup], occ[kGroup];
    HitK<W> h[kGroup];
    int index[kGroup], m = 0, octant = -1;
    for (int p = 0; p < n; ++p) {
        const vbool<W> l = active[p] & finite_rays<W>(rays[p]);
        int o = -1;
        if (!d.wide.empty() && any(l)) {
            const std::uint32_t bits = movemask(l);
            const auto neg = negative_lanes<W>(rays[p].dir, bits);
            if (one_octant(neg, bits)) o = (neg[0] != 0) | (neg[1] != 0) << 1 | (neg[2] != 0) << 2;
        }
        if (octant < 0) octant = o;
        if (o < 0 || o != octant) { // nothing to trace, mixed octants or not the group's octant
            if constexpr (kAny)
                occluded[p] = g.occluded<W>(rays[p], active[p], stats);
            else
                hits[p] = g.intersect<W>(rays[p], active[p], stats);
            continue;
        }
        if (stats) stats->rays += std::uint64_t(count(l));
        group[m] = rays[p], live[m] = l, index[m] = p;
        occ[m] = l & !l;
        h[m] = miss_hits<W>(select(l, rays[p].tmax, vfloat<W>(kInf)));
        ++m;
    }
    if (m == 0) return;
    if (stats)
        traverse_group<W, kAny, true>(d, group, live, m, h, occ, stats);
    else
        traverse_group<W, kAny, false>(d, group, live, m, h, occ, stats);
    for (int k = 0; k < m; ++k) {
        if constexpr (kAny) {
            occluded[index[k]] = occ[k];
        } else {
            // Closest hits leave live as it was: the lanes traced.
            finish_packet<W>(d, h[k], float_mask(h[k].prim >= vint<W>(0)) & live[k]);
            hits[index[k]] = h[k];
        }
    }
}

} // namespace

void Geometry::intersect_group(const RayK<W>* rays, const vbool<W>* active, int n, HitK<W>* hits,
                               bvh::TraversalStats* stats) const {
    trace_group<false>(*this, *data_, rays, active, n, hits, nullptr, stats);
}

void Geometry::occluded_group(const RayK<W>* rays, const vbool<W>* active, int n,
                              vbool<W>* occluded, bvh::TraversalStats* stats) const {
    trace_group<true>(*this, *data_, rays, active, n, nullptr, occluded, stats);
}

template <int K>
vbool<K> Geometry::occluded(const RayK<K>& rays, const vbool<K>& active,
                            bvh::TraversalStats* stats) const {
    const vbool<K> live = active & finite_rays<K>(rays);
    vbool<K> result = live & !live;
    if (stats) stats->rays += std::uint64_t(count(live));
    if (data_->wide.empty() || none(live)) return result;
    if (!coherent<K>(rays, live)) return occluded_singly<K>(*data_, rays, live, stats);
    HitK<K> h = miss_hits<K>(rays.tmax);
    trace_packet<K, true>(*data_, rays, live, h, result, stats);
    return result;
}

const Vec3& Transmission::of(PrimKind kind, std::int32_t prim) const {
    static const Vec3 kOpaque{0, 0, 0};
    const std::vector<Vec3>& l = kind == PrimKind::triangle   ? triangle
                                 : kind == PrimKind::sphere   ? sphere
                                 : kind == PrimKind::cylinder ? cylinder
                                 : kind == PrimKind::box      ? box
                                                              : csg;
    return prim >= 0 && std::size_t(prim) < l.size() ? l[std::size_t(prim)] : kOpaque;
}

void Geometry::set_transmission(Transmission pass) {
    Data& d = *data_;
    d.pass = std::move(pass);
    d.triangle_pass.resize(d.triangle_id.size());
    for (std::size_t i = 0; i < d.triangle_id.size(); ++i)
        d.triangle_pass[i] = d.pass.of(PrimKind::triangle, d.triangle_id[i]);
    for (int slot = 0; slot < 3; ++slot) {
        const PrimKind kind = PrimKind(slot + int(PrimKind::sphere));
        d.shape_pass[slot].resize(d.shape_id[slot].size());
        for (std::size_t i = 0; i < d.shape_id[slot].size(); ++i)
            d.shape_pass[slot][i] = d.pass.of(kind, d.shape_id[slot][i]);
    }
    d.transmits = true;
}

namespace {

/// transmit() for one packet: through and redo per lane (see Geometry::transmit).
template <int K>
void transmit_packet(const Data& d, const RayK<K>& rays, const vbool<K>& active, Passing<K>& pass) {
    const vbool<K> live = active & finite_rays<K>(rays);
    pass.through = Vec3v<K>(Vec3{1, 1, 1});
    pass.redo = live & !live;
    if (d.wide.empty() || none(live)) return;
    if (!d.transmits || !coherent<K>(rays, live)) {
        pass.redo = live;
        return;
    }
    vbool<K> blocked = live & !live;
    traverse_transmit<K>(d, rays, live, blocked, pass);
    pass.through = select(blocked & !pass.redo, Vec3v<K>(Vec3{0, 0, 0}), pass.through);
}

} // namespace

void Geometry::transmit(const RayStream& rays, std::vector<Vec3>& through,
                        std::vector<std::uint8_t>& redo) const {
    through.assign(rays.padded_size(), Vec3{1, 1, 1});
    redo.assign(rays.padded_size(), 0);
    thread_local OctantBins bins;
    const bool binned = bins.bin(rays);
    // The packet at i of `traced`, its results to the stream's rays index(i + l).
    auto trace = [&](const RayStream& traced, std::size_t i, auto&& index) {
        Passing<W> pass;
        transmit_packet<W>(*data_, traced.packet<W>(i), traced.active<W>(i), pass);
        alignas(64) float x[W], y[W], z[W];
        store(x, pass.through.x), store(y, pass.through.y), store(z, pass.through.z);
        const std::uint32_t again = movemask(pass.redo);
        for (int l = 0; l < W && i + std::size_t(l) < traced.size(); ++l) {
            const std::uint32_t j = index(i + std::size_t(l));
            if (j == ~0u) continue; // padding of an octant's group
            through[j] = {x[l], y[l], z[l]};
            redo[j] = (again >> l) & 1u;
        }
    };
    for (std::size_t i = 0; i < rays.size(); i += W)
        if (!binned || !bins.mixed[i / W])
            trace(rays, i, [](std::size_t j) { return std::uint32_t(j); });
    if (binned)
        for (std::size_t i = 0; i < bins.rays.size(); i += W)
            trace(bins.rays, i, [&](std::size_t j) { return bins.source[j]; });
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
