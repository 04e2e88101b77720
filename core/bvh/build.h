#pragma once
// The binned SAH builder: primitive bounds in, a flat tree of Nodes and a primitive order out.

#include <cstdint>
#include <span>
#include <vector>

#include "core/bvh/build_report.h"
#include "core/bvh/config.h"
#include "core/bvh/node.h"
#include "core/math/triangle_input.h"

namespace pips::bvh {

/// One primitive as the builder sees it: its bounds, and who it is.
struct PrimRef {
    AABB bounds;
    std::uint32_t kind;     ///< below 32 (Node::kind); leaves hold one kind
    std::uint32_t index;    ///< in its kind's input list
    Vec3 centroid{0, 0, 0}; ///< filled in by build_tree
};

struct Tree {
    std::vector<Node> nodes; ///< nodes[0] is the root (a leaf when there is one primitive)
    /// References in leaf order; a leaf's `first` indexes this. With spatial splits a
    /// triangle may have several references (in different leaves), each with the bounds of its
    /// part of the triangle.
    std::vector<PrimRef> order;
    std::size_t primitives = 0; ///< input primitives kept (order.size() minus the duplicates)
    int depth = 0;
};

/// The kind tag of triangle references (the geometry's PrimKind::triangle): the only kind whose
/// references index `triangles` below and that spatial splits cut.
inline constexpr std::uint32_t kTriangleKind = 0;

/// Binned SAH build (Wald 2007) with a TBB task per large subtree. Leaves hold one kind of
/// primitive and at most config.max_leaf_size of them; past depth 100 nodes are split at the
/// median, which keeps trees of any size one can build within kMaxDepth (bound_depth in
/// depth_bound.h makes sure). Deterministic: the same input gives the
/// same tree for any thread count. Primitives with empty or NaN bounds are dropped. An empty
/// input gives an empty tree (no nodes). With config.spatial_splits, triangle references
/// (kind triangle, index into `triangles`) may be split by planes into several references, at
/// most config.spatial_split_budget times the input count more in all.
Tree build_tree(std::vector<PrimRef> refs, const Config& config,
                std::span<const TriangleInput> triangles = {});

/// Expected cost of a ray through the tree in primitive tests: the SAH of the final tree.
double sah_cost(const Tree& tree, const Config& config);

} // namespace pips::bvh
