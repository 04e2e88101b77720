#pragma once
// The BVH builder's settings.

namespace pips::bvh {

/// Binned SAH build (Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies",
/// IEEE Symposium on Interactive Ray Tracing 2007).
struct Config {
    int bins = 16;         ///< SAH bins per axis per split
    int max_leaf_size = 8; ///< primitives a leaf may hold (one kind per leaf)
    int min_leaf_size = 1; ///< below this count no split is tried
    /// Cost of a node visit in units of one primitive test. Leaves are tested 8 primitives at a
    /// time, so a visit costs several primitive tests: 4 was fastest for single rays and packets
    /// on the card pile (docs/bvh.md).
    float traversal_cost = 4.0f;
    int parallel_threshold = 4096; ///< subtrees with more primitives are built as TBB tasks
    /// Spatial splits (Stich, Friedrich and Dietrich, "Spatial Splits in Bounding Volume
    /// Hierarchies", HPG 2009): where the best object split's children overlap, triangles may
    /// also be cut by a plane, each side keeping the bounds of its part (docs/bvh.md).
    bool spatial_splits = false;
    /// Extra references spatial splits may make, as a fraction of the input primitives: 0.2
    /// allows 1.2x, Embree's default (max_spatial_split_replications).
    float spatial_split_budget = 0.2f;
};

} // namespace pips::bvh
