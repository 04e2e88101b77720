#pragma once
// CSG trees: boolean solids (union, difference, intersection) over spheres, cylinders, boxes,
// closed triangle meshes and open triangle surfaces, evaluated by span (interval) arithmetic
// along a ray's line. This is the scalar evaluator, the oracle of the packet one (csg_packet.h).
// The model and the coincident-face rule are in docs/csg.md.

#include <cstdint>
#include <vector>

#include "core/geometry/hit.h"
#include "core/geometry/shape_span.h"
#include "core/geometry/shapes.h"
#include "core/math/aabb.h"
#include "core/math/ray.h"

namespace pips::csg {

enum class Op : std::int32_t { leaf = 0, unite = 1, subtract = 2, intersect = 3 };

enum class LeafKind : std::int32_t { sphere = 0, cylinder = 1, box = 2, mesh = 3, surface = 4 };

/// One operand of a tree. Analytic solids keep the inverse of their placement (rays are
/// intersected in object space); meshes and surfaces keep world-space triangles. A mesh must be
/// closed and wound outward ((v1 - v0) x (v2 - v0) points out); a surface is any set of
/// triangles and bounds no volume.
struct Leaf {
    LeafKind kind = LeafKind::sphere;
    Affine world_to_object;
    float radius = 1.0f, height = 2.0f;
    Vec3 half_size{1, 1, 1};
    std::vector<TriangleInput> triangles;
    AABB bounds;
    /// What a Geometry hit on this leaf reports as (kind, prim): by default the leaf's own kind
    /// (triangle for meshes and surfaces) and 0; meshes and surfaces add the triangle's index
    /// within the leaf. Callers point it at their per-kind material lists (Tree::set_source).
    PrimKind source_kind = PrimKind::sphere;
    std::int32_t source_prim = 0;
};

/// How an evaluation skips the subtrees a ray's segment [tmin, tmax] cannot reach (docs/csg.md).
/// node_bounds: each node's box is slab-tested when the evaluation reaches it. leaf_bounds: the
/// ray is tested against every leaf's box in one SIMD sweep before the evaluation, a node is
/// reachable when the leaves it needs are (any leaf for a union, the left operand's for a
/// difference, both operands' and its own box for an intersection), and the evaluation walks
/// only reachable nodes. Both give identical results (the skipped parts have no boundary in
/// the segment); they differ in cost.
enum class Culling : std::int32_t { node_bounds = 0, leaf_bounds = 1 };

/// Work done by one evaluation, for benchmarks (pass a pointer to count, null to not).
struct EvalCounters {
    std::uint64_t leaf_tests = 0;        ///< leaves intersected, counted per ray (lane)
    std::uint64_t packet_leaf_tests = 0; ///< leaves intersected by a packet kernel, per packet
    std::uint64_t combines = 0;          ///< operator sweeps run (per ray, or per packet)
};

/// A node is a leaf (index into Tree::leaves) or an operator over two nodes.
struct Node {
    Op op = Op::leaf;
    std::int32_t a = -1, b = -1; ///< children; for a leaf, a is the leaf index
    AABB bounds;                 ///< union: merge; intersection: overlap; difference: a's
    std::int32_t depth = 1;      ///< nodes on the longest path down to a leaf, this one included
};

/// A crossing of the ray's line with the surface of a leaf: its parameter, the normal there
/// (outward of the volume it bounds at that level of the tree, not normalised; for surfaces the
/// winding normal), the leaf and the primitive within it (the triangle for meshes and surfaces,
/// 0 for analytic solids).
struct Boundary {
    float t = 0;
    Vec3 n{0, 0, 0};
    std::int32_t leaf = -1, prim = -1;
};

/// The part [in.t, out.t) of the line inside a volume (half-open: see docs/csg.md).
struct Span {
    Boundary in, out;
};

/// What a node evaluates to along a line: sorted, disjoint, non-touching spans of its volume and
/// the zero-width hits of its surface operands that survive clipping, sorted by t.
struct Spans {
    std::vector<Span> spans;
    std::vector<Boundary> points;
};

/// The first boundary of the constructed volume in (ray.tmin, ray.tmax].
struct CsgHit {
    bool hit = false;
    Boundary at; ///< at.n is unit length and points out of the constructed volume
};

class Tree {
public:
    /// Leaves; each returns the node index.
    std::int32_t sphere(const SphereInput& s);
    std::int32_t cylinder(const CylinderInput& c);
    std::int32_t box(const BoxInput& b);
    std::int32_t mesh(std::vector<TriangleInput> closed_outward);
    std::int32_t surface(std::vector<TriangleInput> triangles);
    /// Operators over existing nodes; each returns the new node's index.
    std::int32_t unite(std::int32_t a, std::int32_t b);
    std::int32_t subtract(std::int32_t a, std::int32_t b);
    std::int32_t intersect(std::int32_t a, std::int32_t b);

    /// The (kind, prim) that Geometry hits on leaf node `leaf_node` report (see Leaf).
    void set_source(std::int32_t leaf_node, PrimKind kind, std::int32_t prim);

    /// The root is the last node made unless set.
    void set_root(std::int32_t node) { root_ = node; }
    std::int32_t root() const { return root_ >= 0 ? root_ : std::int32_t(nodes_.size()) - 1; }
    const std::vector<Node>& nodes() const { return nodes_; }
    const std::vector<Leaf>& leaves() const { return leaves_; }
    /// The leaves' bounds in SoA (lo x, y, z, hi x, y, z), padded with empty boxes to a
    /// multiple of 16 entries, for the leaf_bounds sweep.
    const float* leaf_box(int field) const { return leaf_box_[field].data(); }

    /// A union whose operands are, down to its leaves, unions and analytic leaves (spheres,
    /// cylinders, boxes; at most kMaxGroup of them) evaluates as one group: its leaves' node
    /// indices in the order an in-order walk meets them (left operands first), `size` of them.
    /// Null (size 0) for every other node.
    static constexpr int kMaxGroup = 64;
    const std::int32_t* union_group(std::int32_t node, int& size) const {
        const Group& g = groups_[std::size_t(node)];
        size = g.size;
        return g.size > 1 ? group_nodes_.data() + g.first : (size = 0, nullptr);
    }

    void set_culling(Culling c) { culling_ = c; }
    Culling culling() const { return culling_; }
    AABB bounds() const { return nodes_.empty() ? AABB{} : nodes_[std::size_t(root())].bounds; }
    std::int32_t depth() const { return nodes_.empty() ? 0 : nodes_[std::size_t(root())].depth; }

private:
    std::int32_t add_leaf(Leaf leaf);
    std::int32_t add_op(Op op, std::int32_t a, std::int32_t b);

    std::vector<Node> nodes_;
    std::vector<Leaf> leaves_;
    std::vector<float> leaf_box_[6];
    struct Group {
        std::uint32_t first = 0;
        std::int32_t size = 0; ///< 1 for an analytic leaf, which unions may group
    };
    std::vector<Group> groups_; ///< per node, into group_nodes_
    std::vector<std::int32_t> group_nodes_;
    std::int32_t root_ = -1;
    Culling culling_ = Culling::leaf_bounds;
};

/// The spans of one leaf along the ray's whole line (its tmin and tmax are ignored).
Spans leaf_spans(const Leaf& leaf, std::int32_t leaf_index, const Ray& ray);

/// The span of an analytic leaf (sphere, cylinder, box) along the ray's whole line, in object
/// space (t along the world ray), and the world normal (not normalised) at its entry or exit:
/// the numbers leaf_spans reports, without building a Spans; zero when the span is empty.
ShapeSpan<1> analytic_span(const Leaf& leaf, const Ray& ray);
Vec3 analytic_normal(const Leaf& leaf, const Ray& ray, bool exit);

/// Combines the results of two operands: volumes pointwise by op (subtracted boundaries get
/// their normals flipped); surface hits of an operand are kept where the other operand's volume
/// is (intersect) or is not (unite, subtract: only the left operand's) at their t.
Spans combine(Op op, const Spans& a, const Spans& b);

/// Whether t lies in one of the half-open spans.
bool inside(const std::vector<Span>& spans, float t);

/// The spans of a node along the ray's line, restricted to what can matter inside
/// [ray.tmin, ray.tmax]: subtrees whose bounds that segment misses evaluate to nothing.
Spans evaluate(const Tree& tree, std::int32_t node, const Ray& ray);

/// Closest boundary of the tree's volume (or surviving surface hit) in (ray.tmin, ray.tmax].
/// Non-finite rays (origin, direction, tmin; NaN tmax) and zero directions hit nothing.
/// The tree's culling mode decides how subtrees are skipped; counters, if given, are added to.
CsgHit intersect1(const Tree& tree, const Ray& ray, EvalCounters* counters = nullptr);
/// Whether any such boundary lies in (ray.tmin, ray.tmax]; interior leaf boundaries never count.
bool occluded1(const Tree& tree, const Ray& ray, EvalCounters* counters = nullptr);

/// Which nodes the ray's segment can reach under Culling::leaf_bounds: reach[i] is 1 or 0 for
/// node i, for every node of the tree (reach holds tree.nodes().size() entries).
void reachable1(const Tree& tree, const Ray& ray, std::uint8_t* reach);

/// The first boundary of already evaluated spans in (tmin, tmax] (normal not yet normalised).
CsgHit first_boundary(const Spans& s, float tmin, float tmax);

/// Whether a point is inside the tree's volume, classified leaf by leaf (surfaces: never) and
/// combined by the operators: the membership oracle of the tests. Boundaries count as inside.
bool contains(const Tree& tree, std::int32_t node, const Vec3& p);

} // namespace pips::csg
