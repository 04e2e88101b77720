#pragma once
// Geometry: every primitive of a scene in SoA arrays ordered by the BVH over them, and the
// traversal kernels: closest hit and any hit, for one ray and for a packet of K rays.

#include <memory>
#include <vector>

#include "core/bvh/build_report.h"
#include "core/bvh/config.h"
#include "core/bvh/stats.h"
#include "core/geometry/csg.h"
#include "core/geometry/hit.h"
#include "core/geometry/ray_stream.h"
#include "core/geometry/shapes.h"
#include "core/math/aabb.h"

namespace pips {

/// Packets traced together by the whole-stream entry points (Geometry::intersect_group).
inline constexpr int kGroup = 8;

struct GeometryInput {
    std::vector<TriangleInput> triangles;
    std::vector<SphereInput> spheres;
    std::vector<CylinderInput> cylinders;
    std::vector<BoxInput> boxes;
    /// Each tree is one BVH primitive with the tree's bounds; its hits report the leaf's
    /// csg::Leaf::source_kind and source_prim (plus the triangle within a mesh or surface leaf),
    /// u = v = 0, and the normal out of the constructed volume.
    std::vector<csg::Tree> csg;
};

/// What each primitive lets through to a light, for Geometry::transmit: per kind and input
/// index (as Hit::kind and Hit::prim after a hit), a colour; (0, 0, 0) for an opaque surface.
/// Lists may be left empty (everything of that kind is opaque).
struct Transmission {
    std::vector<Vec3> triangle, sphere, cylinder, box, csg;

    const Vec3& of(PrimKind kind, std::int32_t prim) const;
};

class Geometry {
public:
    /// Builds the BVH (binned SAH, parallel) and the per-kind SoA arrays in BVH order.
    static Geometry build(const GeometryInput& input, const bvh::Config& config = {},
                          bvh::BuildReport* report = nullptr);

    Geometry();
    Geometry(Geometry&&) noexcept;
    Geometry& operator=(Geometry&&) noexcept;
    ~Geometry();

    /// Closest hit in (ray.tmin, ray.tmax]; hit.prim = -1 and hit.t = ray.tmax when none. A ray
    /// with a non-finite origin, direction or tmin, a NaN tmax, or a zero direction hits nothing
    /// (t = +inf). Triangles with a non-finite vertex are dropped by build. With stats, the
    /// traversal's work is added to it (a counting instantiation of the kernel; without, none).
    Hit intersect1(const Ray& ray, bvh::TraversalStats* stats = nullptr) const;
    /// The work of intersect1 on this ray: node visits and primitive tests (the cost AOV).
    bvh::TraversalStats count1(const Ray& ray) const;
    /// Whether anything is hit in (ray.tmin, ray.tmax].
    bool occluded1(const Ray& ray, bvh::TraversalStats* stats = nullptr) const;

    /// The same for K coherent rays; inactive lanes are neither traced nor written (their hit
    /// fields are unspecified). K = W, and 8 where W = 16.
    template <int K>
    HitK<K> intersect(const RayK<K>& rays, const vbool<K>& active,
                      bvh::TraversalStats* stats = nullptr) const;
    template <int K>
    vbool<K> occluded(const RayK<K>& rays, const vbool<K>& active,
                      bvh::TraversalStats* stats = nullptr) const;

    /// Packets rays[0, n) of W rays (n <= kGroup), closest hits into hits[0, n): those that
    /// share the first coherent packet's octant traced together (bvh::traverse_group: one
    /// frustum and one child order for all of them), the others as intersect<W> traces them.
    void intersect_group(const RayK<W>* rays, const vbool<W>* active, int n, HitK<W>* hits,
                         bvh::TraversalStats* stats = nullptr) const;
    /// The same for any hits: occluded[p] the lanes of packet p that hit something.
    void occluded_group(const RayK<W>* rays, const vbool<W>* active, int n, vbool<W>* occluded,
                        bvh::TraversalStats* stats = nullptr) const;

    /// Whole streams, in runs of kGroup packets (intersect_group; rays that are padding stay
    /// misses); the results are sized to rays.padded_size(). The rays of packets that straddle
    /// a sign change of a direction component are traced regrouped by octant (each group padded
    /// to whole packets), so that they stay coherent instead of going one ray at a time; the
    /// other packets in place.
    void intersect(const RayStream& rays, HitStream& hits,
                   bvh::TraversalStats* stats = nullptr) const;
    void occluded(const RayStream& rays, std::vector<std::uint8_t>& occluded,
                  bvh::TraversalStats* stats = nullptr) const;
    /// Rays [first, last) of a stream, for threads that split it: first must be a multiple of
    /// W, and the results already sized to rays.padded_size(); packets straddling `last` write
    /// all their lanes.
    void intersect(const RayStream& rays, std::size_t first, std::size_t last, HitStream& hits,
                   bvh::TraversalStats* stats = nullptr) const;
    void occluded(const RayStream& rays, std::size_t first, std::size_t last,
                  std::vector<std::uint8_t>& occluded, bvh::TraversalStats* stats = nullptr) const;

    /// The table transmit() reads; until set, transmit() leaves every ray to the caller.
    void set_transmission(Transmission pass);
    /// For each ray of a stream (a segment toward a light): the product of what every surface it
    /// crosses in (tmin, tmax] lets through, (0, 0, 0) once it crosses an opaque one, from one
    /// traversal that does not stop at transparent surfaces; a CSG tree adds all its boundaries
    /// in the segment from one evaluation. redo[i] = 1 (through[i] unspecified) for the rays
    /// this does not answer: those that cross a transparent surface outside a CSG tree (a
    /// triangle could be crossed twice at a shared edge, or stored twice in the tree) or whose
    /// packet is not coherent; the caller traces them surface by surface with intersect. Both
    /// results are sized to rays.padded_size().
    void transmit(const RayStream& rays, std::vector<Vec3>& through,
                  std::vector<std::uint8_t>& redo) const;

    AABB bounds() const;
    std::size_t triangle_count() const;
    std::size_t shape_count() const;

    /// The arrays and nodes, opaque outside geometry.cpp.
    struct Data;

private:
    std::unique_ptr<Data> data_;
};

} // namespace pips
